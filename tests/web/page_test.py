"""The browser page used as a person would, in headless Chromium.

Serves the built page, drives Chromium over the DevTools protocol and checks:
the canvas shows fluid; an arrow key moves the fluid that way; a click and
drag adds particles; Space turns gravity off in the status line; a bad scene
file shows the messages `ooze check` gives for it. Keeps a screenshot.

Usage: page_test.py WEB_DIR OOZE_BINARY SCREENSHOT_PNG
"""

import base64
import functools
import http.server
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

import websocket  # Debian's python3-websocket

WIDTH, HEIGHT = 960, 600


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(directory):
    handler = functools.partial(QuietHandler, directory=directory)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", free_port()), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


class Browser:
    """Headless Chromium and one page, over the DevTools protocol."""

    def __init__(self):
        chromium = shutil.which("chromium") or shutil.which("chromium-browser")
        if not chromium:
            raise SystemExit("page_test: no chromium (Debian package chromium)")
        self.profile = tempfile.mkdtemp(prefix="ooze-chromium-")
        port = free_port()
        self.process = subprocess.Popen(
            [chromium, "--headless=new", f"--remote-debugging-port={port}",
             f"--user-data-dir={self.profile}", f"--window-size={WIDTH},{HEIGHT}",
             "--no-first-run", "--no-default-browser-check", "--no-sandbox",
             "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.ws = websocket.create_connection(self._page_socket(port), timeout=60)
        self.next_id = 0

    def _page_socket(self, port):
        deadline = time.time() + 30
        while time.time() < deadline:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json") as r:
                    pages = [t for t in json.load(r) if t["type"] == "page"]
                if pages:
                    return pages[0]["webSocketDebuggerUrl"]
            except OSError:
                pass
            time.sleep(0.2)
        raise SystemExit("page_test: chromium did not start its DevTools server")

    def send(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})

    def evaluate(self, expression):
        result = self.send("Runtime.evaluate", expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def key(self, key, code, key_code, text=""):
        for kind in ("keyDown", "keyUp"):
            self.send("Input.dispatchKeyEvent", type=kind, key=key, code=code,
                      windowsVirtualKeyCode=key_code, nativeVirtualKeyCode=key_code,
                      text=text if kind == "keyDown" else "")

    def mouse(self, kind, x, y, buttons=0):
        self.send("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left",
                  buttons=buttons, clickCount=1)

    def close(self):
        self.ws.close()
        self.process.terminate()
        self.process.wait(timeout=20)
        shutil.rmtree(self.profile, ignore_errors=True)


# The canvas's pixels of fluid (blue well above red: water's colour on the
# dark tank) and their centroid, as fractions of the canvas.
FLUID_PIXELS = """(() => {
  const c = document.getElementById('canvas');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const g = t.getContext('2d');
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, t.width, t.height).data;
  let n = 0, sx = 0, sy = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (d[i + 2] > 150 && d[i + 2] > d[i] + 60) {
      const p = i / 4;
      ++n; sx += p % t.width; sy += Math.floor(p / t.width);
    }
  }
  return {count: n, share: n / (t.width * t.height),
          x: n ? sx / n / t.width : 0, y: n ? sy / n / t.height : 0};
})()"""


def status(browser):
    return browser.evaluate("document.getElementById('status')?.textContent ?? ''")


def wait_for(what, probe, seconds=60):
    deadline = time.time() + seconds
    while time.time() < deadline:
        value = probe()
        if value:
            return value
        time.sleep(0.25)
    raise AssertionError(f"timed out waiting for {what}")


def particle_count(browser):
    match = re.search(r"(\d+) particles", status(browser))
    return int(match.group(1)) if match else -1


def check(condition, message, failures):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def run(web_dir, ooze_binary, screenshot, failures):
    server = serve(web_dir)
    browser = Browser()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/?scene=dam_break"
        browser.send("Page.enable")
        browser.send("Page.navigate", url=url)
        wait_for("the page to step the world",
                 lambda: re.search(r"t = (0\.[1-9]|[1-9])", status(browser) or ""))

        fluid = browser.evaluate(FLUID_PIXELS)
        # The dam break's column fills about 1.2 / 6 of the tank's area.
        check(fluid["share"] > 0.05, f"the canvas shows fluid ({fluid['share']:.1%} of it)", failures)

        before = browser.evaluate(FLUID_PIXELS)
        browser.key("ArrowUp", "ArrowUp", 38)
        wait_for("gravity up in the status line", lambda: "gravity (0.00, 9.81)" in status(browser))
        time.sleep(2.0)
        after = browser.evaluate(FLUID_PIXELS)
        # Pixels run downwards: fluid falling up moves its centroid to smaller y.
        check(after["y"] < before["y"] - 0.03,
              f"ArrowUp moves the fluid up (centroid y {before['y']:.3f} -> {after['y']:.3f})", failures)

        browser.key(" ", "Space", 32, " ")
        check(bool(wait_for("gravity off", lambda: "gravity off" in status(browser), 10)),
              "Space: the status line says gravity off", failures)

        count = particle_count(browser)
        x0, y0 = int(WIDTH * 0.35), int(HEIGHT * 0.5)
        browser.mouse("mouseMoved", x0, y0)
        browser.mouse("mousePressed", x0, y0, buttons=1)
        for k in range(20):
            browser.mouse("mouseMoved", x0 + 6 * k, y0 + 2 * k, buttons=1)
            time.sleep(0.05)
        browser.mouse("mouseReleased", x0 + 120, y0 + 40)
        grown = wait_for("particles emitted", lambda: particle_count(browser) > count + 20, 20)
        check(bool(grown), f"a click and drag emits: {count} -> {particle_count(browser)} particles",
              failures)

        bad_dir = tempfile.mkdtemp(prefix="ooze-bad-scene-")
        bad = os.path.join(bad_dir, "bad_scene.json")
        with open(bad, "w") as f:
            f.write('{\n  "name": "bad",\n  "spacing": -1\n}\n')
        expected = subprocess.run([ooze_binary, "check", "bad_scene.json"], cwd=bad_dir,
                                  capture_output=True, text=True).stderr.strip()
        document = browser.send("DOM.getDocument")
        node = browser.send("DOM.querySelector", nodeId=document["root"]["nodeId"],
                            selector="#scene-file")
        browser.send("DOM.setFileInputFiles", files=[bad], nodeId=node["nodeId"])
        message = lambda: browser.evaluate("document.getElementById('message').textContent")
        wait_for("the scene's error message", lambda: "bad_scene.json" in message(), 10)
        shown = message()
        check(expected != "" and shown.strip() == expected,
              f"a bad scene file shows `ooze check`'s messages:\n{shown.strip()}", failures)
        check(particle_count(browser) > count,
              "the refused file leaves the world as it was", failures)

        # A link carries the scene and its overrides, as `ooze run --set` takes them.
        base = f"http://127.0.0.1:{server.server_address[1]}/"
        browser.send("Page.navigate", url=base + "?scene=honey_coil&materials.honey.viscosity_linear=2")
        loaded = wait_for("the linked scene", lambda: "honey_coil" in status(browser), 30)
        linear = browser.evaluate("""[...document.querySelectorAll('.parameter')]
            .filter((row) => row.textContent.startsWith('viscosity (linear)'))
            .map((row) => row.querySelector('input').value)[0]""")
        check(bool(loaded) and linear is not None and abs(10 ** float(linear) - 2) < 1e-6,
              f"a link's override reaches the material (honey's linear viscosity {linear})", failures)

        picture = browser.send("Page.captureScreenshot", format="png")
        with open(screenshot, "wb") as f:
            f.write(base64.b64decode(picture["data"]))
        print(f"screenshot {screenshot}")
    finally:
        browser.close()
        server.shutdown()


def main():
    web_dir, ooze_binary, screenshot = (os.path.abspath(a) for a in sys.argv[1:4])
    failures = []
    run(web_dir, ooze_binary, screenshot, failures)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
