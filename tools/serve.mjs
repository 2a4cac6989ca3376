// A static file server for www/ on localhost (no dependencies). Prints the address. Like
// nginx's gzip_static, it answers a client that accepts gzip with the precompressed `X.gz`
// beside a requested `X` (the build writes them for the page's text files), so the page's
// own files travel compressed as they would from any production server.
//   node tools/serve.mjs [--port N]     (default $PORT, else 8080; the next free port if taken)
import { createServer } from "node:http";
import { readFile, stat } from "node:fs/promises";
import { fileURLToPath } from "node:url";
import path from "node:path";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "www");
const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json",
  ".csv": "text/csv; charset=utf-8",
  ".wasm": "application/wasm",
  ".png": "image/png",
  ".svg": "image/svg+xml",
  ".ts": "text/plain; charset=utf-8",
};

/** Serve www/ on `port` (0 for any free port). Resolves to the server once it listens. */
export function serve(port = 0, host = "127.0.0.1") {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, "http://localhost");
      let file = path.resolve(root, "." + decodeURIComponent(url.pathname));
      const inside = path.relative(root, file);
      if (inside.startsWith("..") || path.isAbsolute(inside)) {
        res.writeHead(403).end("forbidden");
        return;
      }
      if ((await stat(file).catch(() => null))?.isDirectory()) file = path.join(file, "index.html");
      const type = TYPES[path.extname(file)] ?? "application/octet-stream";
      const gzip = /\bgzip\b/.test(req.headers["accept-encoding"] ?? "") && !file.endsWith(".gz");
      // A .gz older than its file (the file was edited after the build) is not used.
      const [plain, gz] = gzip ? await Promise.all([stat(file).catch(() => null), stat(`${file}.gz`).catch(() => null)]) : [];
      const packed = plain && gz && gz.mtimeMs >= plain.mtimeMs ? await readFile(`${file}.gz`).catch(() => null) : null;
      if (packed) {
        res.writeHead(200, { "content-type": type, "content-encoding": "gzip", vary: "accept-encoding" });
        res.end(packed);
        return;
      }
      const body = await readFile(file);
      res.writeHead(200, { "content-type": type });
      res.end(body);
    } catch {
      res.writeHead(404, { "content-type": "text/plain" }).end("not found");
    }
  });
  return new Promise((resolve, reject) => {
    server.once("error", reject);
    server.listen(port, host, () => resolve(server));
  });
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const at = process.argv.indexOf("--port");
  let port = Number(at >= 0 ? process.argv[at + 1] : process.env.PORT ?? 8080);
  for (;;) {
    try {
      await serve(port);
      break;
    } catch (e) {
      if (e.code !== "EADDRINUSE") throw e;
      port += 1;
    }
  }
  console.log(`aloft page: http://localhost:${port}/   (serving ${root}; Ctrl-C to stop)`);
}
