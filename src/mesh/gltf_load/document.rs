//! From JSON text to a validated `gltf::Document`, with this loader's policy on extensions.

use gltf::Document;
use gltf::json::mesh::Semantic;
use gltf::json::validation::{Checked, Error as ValidationError, Validate};
use gltf::json::{self, Path};

use crate::mesh::MeshError;

/// Extensions a file may require that we honour: `KHR_mesh_quantization` is decoded by the
/// accessor reader; the others only concern materials, textures, lights or metadata, which a mesh
/// does not carry, so its geometry is right without them. (`KHR_materials_*` are allowed by
/// prefix.)
const SUPPORTED_REQUIRED: &[&str] = &[
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    "KHR_texture_basisu",
    "KHR_lights_punctual",
    "KHR_xmp_json_ld",
    "EXT_texture_webp",
    "EXT_texture_avif",
];

/// The most JSON objects a glTF's text may hold. A glTF's JSON describes the scene (nodes,
/// meshes, accessors); its geometry is in binary buffers. Parsed, each object costs gltf-json a
/// few hundred bytes however short its text (`{}` is 2 bytes), so without a count 16 MB of
/// empty materials took 1.8 GB (issue 17, about 340 bytes an object); counted first, this
/// bounds the parse to about 45 MB (131 000 empty nodes or materials: no rise of the CLI's peak
/// memory, 130 MB with the GPU's).
pub const MAX_JSON_OBJECTS: usize = 1 << 17;

/// The most elements all of a glTF JSON's arrays may hold together (a node's 8 M children took
/// 722 MB before the validation refused them): 2 M children raise the CLI's peak memory by 62 MB.
pub const MAX_JSON_ARRAY_ELEMENTS: usize = 1 << 21;

/// How many validation problems a message lists before summarizing the rest.
const LISTED_PROBLEMS: usize = 5;

/// Parses and validates the glTF JSON.
///
/// We run gltf's validation ourselves instead of `Gltf::from_slice` because it rejects two kinds of
/// valid files: those requiring `KHR_mesh_quantization` (which gltf 1.4 does not know but we
/// decode), and those with application-specific attributes such as `_BATCHID` (parsed as invalid
/// semantics without gltf's `extras` feature; we never read them). Everything else it reports is
/// an error: after validation, the gltf crate's own lookups (which `unwrap` indices) are safe.
pub(super) fn parse(json_text: &[u8]) -> Result<Document, MeshError> {
    let size = json_text.len();
    let json_text = trim(json_text);
    if json_text.is_empty() {
        return Err(MeshError(if size == 0 {
            "the file is empty: not a glTF file".to_string()
        } else {
            format!("the file's {size} bytes are all zeros or blanks: not a glTF file")
        }));
    }
    check_json_counts(json_text)?;
    let root: json::Root = json::deserialize::from_slice(json_text)
        .map_err(|e| MeshError(format!("not a valid glTF file (JSON): {e}")))?;
    check_required_extensions(&root.extensions_required)?;
    check_position_indices(&root)?;

    let mut problems = Vec::new();
    root.validate(&root, Path::new, &mut |path: &dyn Fn() -> Path, error| {
        let path = path();
        if !tolerated(&path, error) {
            problems.push(format!("{path}: {error}"));
        }
    });
    if !problems.is_empty() {
        let mut message = format!(
            "invalid glTF: {}",
            problems[..problems.len().min(LISTED_PROBLEMS)].join("; ")
        );
        if problems.len() > LISTED_PROBLEMS {
            message += &format!("; and {} more problems", problems.len() - LISTED_PROBLEMS);
        }
        return Err(MeshError(message));
    }
    Ok(Document::from_json_without_validation(root))
}

/// Counts the objects and array elements of the JSON text before it is parsed, in one pass
/// over its bytes (strings skipped, escapes included), and refuses a text past
/// [`MAX_JSON_OBJECTS`] or [`MAX_JSON_ARRAY_ELEMENTS`]: what it would cost is known before
/// it is built. Malformed JSON is left to the parser's message.
fn check_json_counts(text: &[u8]) -> Result<(), MeshError> {
    let (mut objects, mut elements) = (0usize, 0usize);
    // For each open container, whether it is an array and whether it has an element yet.
    let mut open: Vec<(bool, bool)> = Vec::new();
    let (mut in_string, mut escaped) = (false, false);
    for &b in text {
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
            continue;
        }
        // The first byte of a value inside an array counts it as an element.
        if let Some((true, seen)) = open.last_mut()
            && !*seen
            && !b.is_ascii_whitespace()
            && b != b']'
        {
            *seen = true;
            elements += 1;
        }
        match b {
            b'"' => in_string = true,
            b'{' => {
                objects += 1;
                open.push((false, false));
            }
            b'[' => open.push((true, false)),
            b'}' | b']' => {
                open.pop();
            }
            b',' => {
                if let Some((true, seen)) = open.last_mut() {
                    *seen = false;
                }
            }
            _ => {}
        }
        if objects > MAX_JSON_OBJECTS {
            return Err(MeshError(format!(
                "the glTF's JSON has more than {MAX_JSON_OBJECTS} objects (materials, nodes, \
                 accessors, ...), the limit of this loader: refused before parsing it"
            )));
        }
        if elements > MAX_JSON_ARRAY_ELEMENTS {
            return Err(MeshError(format!(
                "the glTF's JSON has more than {MAX_JSON_ARRAY_ELEMENTS} array elements, the \
                 limit of this loader: refused before parsing it"
            )));
        }
    }
    Ok(())
}

/// Refuses a file that needs an extension we cannot honour, naming it.
fn check_required_extensions(required: &[String]) -> Result<(), MeshError> {
    let missing: Vec<&str> = required
        .iter()
        .map(String::as_str)
        .filter(|name| !(SUPPORTED_REQUIRED.contains(name) || name.starts_with("KHR_materials_")))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let compressed = missing.iter().any(|name| {
        matches!(
            *name,
            "KHR_draco_mesh_compression" | "EXT_meshopt_compression"
        )
    });
    let hint = if compressed {
        " (its geometry is compressed: export it again without mesh compression)"
    } else {
        ""
    };
    let plural = if missing.len() > 1 { "s" } else { "" };
    Err(MeshError(format!(
        "this file requires the glTF extension{plural} {}, which this loader does not \
         support{hint}",
        missing.join(", ")
    )))
}

/// gltf-json 1.4's validation indexes the accessor array with each POSITION index unchecked (a
/// panic for an index past the end), so those indices are checked before it runs.
fn check_position_indices(root: &json::Root) -> Result<(), MeshError> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&Checked::Valid(Semantic::Positions));
            if let Some(index) = position.filter(|i| i.value() >= root.accessors.len()) {
                return Err(MeshError(format!(
                    "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION names accessor \
                     {}, but there are {}",
                    index.value(),
                    root.accessors.len()
                )));
            }
        }
    }
    Ok(())
}

/// The validation reports we deliberately accept (see [`parse`]).
fn tolerated(path: &Path, error: ValidationError) -> bool {
    let path = path.as_str();
    (error == ValidationError::Unsupported && path.starts_with("extensionsRequired"))
        || (error == ValidationError::Invalid && path.ends_with("[\"<invalid semantic name>\"]"))
}

/// Drops a UTF-8 byte-order mark and the padding (spaces, NULs) some writers leave around the JSON.
fn trim(text: &[u8]) -> &[u8] {
    let text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(text);
    let is_padding = |b: &u8| b.is_ascii_whitespace() || *b == 0;
    let start = text
        .iter()
        .position(|b| !is_padding(b))
        .unwrap_or(text.len());
    let end = text
        .iter()
        .rposition(|b| !is_padding(b))
        .map_or(start, |i| i + 1);
    &text[start..end]
}
