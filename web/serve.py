#!/usr/bin/env python3
"""The demo's static server (scripts/demo.sh): the repository on 127.0.0.1, with the WASM, JS,
HTML and glTF files gzip-compressed for clients that accept it (the 6.0 MB module is 2.4 MB on
the wire), compressed once per file version and kept in memory. Not for production: any static
HTTPS host that compresses does the same."""

import gzip
import http.server
import os
import sys

COMPRESSED_TYPES = (".wasm", ".js", ".mjs", ".html", ".css", ".json", ".gltf", ".glb", ".bin")
_cache = {}


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".mjs": "text/javascript"}

    def send_head(self):
        path = self.translate_path(self.path)
        accepts = "gzip" in self.headers.get("Accept-Encoding", "")
        if not (accepts and os.path.isfile(path) and path.endswith(COMPRESSED_TYPES)):
            return super().send_head()
        stat = os.stat(path)
        key = (path, stat.st_mtime_ns, stat.st_size)
        body = _cache.get(key)
        if body is None:
            with open(path, "rb") as f:
                body = gzip.compress(f.read(), compresslevel=9)
            _cache[key] = body
        self.send_response(200)
        self.send_header("Content-Type", self.guess_type(path))
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-cache")
        self.end_headers()
        self.body = body
        return None

    def do_GET(self):
        self.body = None
        f = self.send_head()
        if self.body is not None:
            self.wfile.write(self.body)
        elif f:
            try:
                self.copyfile(f, self.wfile)
            finally:
                f.close()


if __name__ == "__main__":
    port = int(sys.argv[1]) if len(sys.argv) > 1 else 8080
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    os.chdir(root)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), Handler)
    print(f"serving {root} on http://127.0.0.1:{server.server_address[1]}/", flush=True)
    server.serve_forever()
