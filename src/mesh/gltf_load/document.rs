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
