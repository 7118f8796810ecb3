#!/usr/bin/env python3
"""Drives the real `ooze view` sandbox on a private Xvfb with xdotool.

usage: /usr/bin/python3 tests/gui/sandbox_test.py PATH_TO_OOZE

The contract (the GUI spec) is the status file and the key bindings: every
input the app handles appends an "input" line to --status-file, so each step
sends one input and then polls that file for a line that reflects it.

Exit status: 0 all checks passed, 1 some check failed, 77 skipped (Xvfb or
xdotool is not installed).
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import png  # noqa: E402  (needs the sys.path line above)

SKIP = 77
GRAVITY = 9.81
FIRST_LINE_TIMEOUT = 20.0  # the app may compile shaders on a software GL
INPUT_TIMEOUT = 5.0  # how long an input may take to show up in the status file
STATUS_FIELDS = ("event", "time", "sim_time", "fps", "particles", "bodies", "gravity",
                 "paused", "material", "views", "tool", "last_action", "scene", "screenshot",
                 "panel_message")
# The panel (panel.cpp) is 360 px wide at the window's right edge, its rows
# 23 px apart. At the start the Tools and Views headers are open and the
# others closed, so the Bodies header is the 15th row, at y = 335, and once
# open its "body size" slider is two rows below.
PANEL_LABEL_X, PANEL_SLIDER_X = 307, 236  # from the right edge
BODIES_HEADER_Y, BODY_SIZE_Y = 335, 381
# Then the Materials header, the row above; once open, its first material
# (water) is the row below it, and water's density slider two rows further,
# after its colour.
MATERIALS_HEADER_Y, WATER_NODE_Y, WATER_DENSITY_Y = 312, 335, 381

results = []  # (name, passed, reason)


def check(name, passed, reason=""):
    """Records and prints one named check; reason says why it failed (printed
    only on failure, so it may describe the expectation)."""
    passed = bool(passed)
    results.append((name, passed, reason))
    if passed:
        print("PASS  " + name, flush=True)
    else:
        print("FAIL  %s  -- %s" % (name, reason or "(no reason given)"), flush=True)
    return passed


def log(msg):
    print("      " + msg, flush=True)


# --------------------------------------------------------------------------- X server


def free_display_number(start=90):
    """First display number with neither a socket nor a lock file."""
    for n in range(start, start + 400):
        socket, lock = "/tmp/.X11-unix/X%d" % n, "/tmp/.X%d-lock" % n
        if not os.path.exists(socket) and not os.path.exists(lock):
            return n
    raise RuntimeError("no free X display number")


class Xvfb:
    """A private X server; stop() always kills it."""

    def __init__(self, logdir):
        self.proc = None
        self.display = None
        self.logfile = open(os.path.join(logdir, "xvfb.log"), "w")

    def start(self):
        start = 90
        for _ in range(5):  # another process may grab the same number: try the next
            n = free_display_number(start)
            self.proc = subprocess.Popen(["Xvfb", ":%d" % n, "-screen", "0", "1600x900x24",
                                          "-nolisten", "tcp"],
                                         stdout=self.logfile, stderr=subprocess.STDOUT)
            self.display = ":%d" % n
            if self._wait_ready(n):
                return self.display
            self.stop()
            start = n + 1
        raise RuntimeError("could not start Xvfb (see xvfb.log)")

    def _wait_ready(self, n, timeout=10.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.proc.poll() is not None:
                return False
            if os.path.exists("/tmp/.X11-unix/X%d" % n):
                # The socket exists; make sure the server answers.
                r = subprocess.run(["xdotool", "getdisplaygeometry"], env=self.env(),
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   timeout=5)
                if r.returncode == 0:
                    return True
            time.sleep(0.1)
        return False

    def env(self):
        env = dict(os.environ)
        env["DISPLAY"] = self.display
        env.pop("WAYLAND_DISPLAY", None)  # make SDL use X11, i.e. our Xvfb
        return env

    def stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc = None


# --------------------------------------------------------------------------- xdotool


class Xdo:
    def __init__(self, env):
        self.env = env
        self.window = None

    def run(self, *args, check_rc=False):
        r = subprocess.run(["xdotool"] + [str(a) for a in args], env=self.env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=10)
        if check_rc and r.returncode != 0:
            raise RuntimeError("xdotool %s failed: %s" % (" ".join(map(str, args)),
                                                          r.stderr.strip()))
        return r

    def geometry(self, wid):
        """(x, y, width, height) of a window, or None."""
        r = self.run("getwindowgeometry", "--shell", wid)
        if r.returncode != 0:
            return None
        vals = dict(line.split("=", 1) for line in r.stdout.split() if "=" in line)
        try:
            return tuple(int(vals[k]) for k in ("X", "Y", "WIDTH", "HEIGHT"))
        except (KeyError, ValueError):
            return None

    def find_window(self, app, timeout=15.0):
        """The app's window: by class "ooze" or by name "Ooze" (SDL sets the
        class from the program name and the name from the title). Polls
        without --sync so that a missing window cannot hang the test."""
        deadline = time.time() + timeout
        while time.time() < deadline and app.poll() is None:
            for how in (("--class", "ooze"), ("--name", "Ooze")):
                r = self.run("search", "--onlyvisible", *how)
                ids = [w for w in r.stdout.split() if w.isdigit()]
                if ids:
                    # Several matches (e.g. a helper window): take the largest.
                    sized = [(self.geometry(w) or (0, 0, 0, 0), w) for w in ids]
                    sized.sort(key=lambda g: g[0][2] * g[0][3])
                    self.window = sized[-1][1]
                    log("window %s found by %s %s, geometry %r"
                        % (self.window, how[0], how[1], sized[-1][0]))
                    return self.window
            time.sleep(0.25)
        return None

    def focus(self):
        """Gives the window keyboard focus. There is no window manager on the
        Xvfb, so windowactivate (which needs one) may fail: windowfocus
        (XSetInputFocus) is what matters; the pointer is also put inside."""
        self.run("windowraise", self.window)
        self.run("windowfocus", self.window)
        self.run("windowactivate", self.window)
        w, h = self.size()
        self.move(w // 2, h // 2)
        r = self.run("getwindowfocus")
        log("focus is on window %s (app window %s)" % (r.stdout.strip(), self.window))

    def size(self):
        g = self.geometry(self.window)
        return (g[2], g[3]) if g else (1280, 720)

    def key(self, name):
        # No --window: that would use XSendEvent, whose synthetic events SDL
        # ignores. Plain `key` goes through XTEST to the focused window.
        self.run("key", "--clearmodifiers", name, check_rc=True)

    def move(self, x, y):
        self.run("mousemove", "--window", self.window, int(x), int(y), check_rc=True)

    def down(self, button=1):
        self.run("mousedown", button, check_rc=True)

    def up(self, button=1):
        self.run("mouseup", button, check_rc=True)


# --------------------------------------------------------------------------- status file


class StatusFile:
    """Reads the app's status file (one JSON object per line) incrementally."""

    def __init__(self, path, app):
        self.path = path
        self.app = app
        self.lines = []
        self.bad_lines = []
        self._pos = 0
        self._partial = b""

    def poll(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(self._pos)
                data = f.read()
        except FileNotFoundError:
            return
        self._pos += len(data)
        data = self._partial + data
        *complete, self._partial = data.split(b"\n")
        for raw in complete:
            if not raw.strip():
                continue
            try:
                obj = json.loads(raw)
                if not isinstance(obj, dict):
                    raise ValueError("not an object")
                self.lines.append(obj)
            except ValueError:
                self.bad_lines.append(raw.decode("utf-8", "replace"))

    def mark(self):
        """Index after the lines seen so far: wait_for looks only past it."""
        self.poll()
        return len(self.lines)

    def last(self):
        self.poll()
        return self.lines[-1] if self.lines else None

    def wait_for(self, predicate, since, timeout=INPUT_TIMEOUT, events=("input",)):
        """First line at index >= since with an event in events for which
        predicate(line) holds; None on timeout or if the app exits."""
        deadline = time.time() + timeout
        while True:
            self.poll()
            for line in self.lines[since:]:
                if (events is None or line.get("event") in events) and _safe(predicate, line):
                    return line
            if time.time() >= deadline:
                return None
            if self.app.poll() is not None:
                self.poll()  # last chance: lines written just before exit
                for line in self.lines[since:]:
                    if (events is None or line.get("event") in events) and _safe(predicate, line):
                        return line
                return None
            time.sleep(0.05)

    def describe_since(self, since, limit=4):
        """The last few input lines after since, for failure messages."""
        inputs = [l for l in self.lines[since:] if l.get("event") == "input"]
        if not inputs:
            return "no input line at all after the input (app %s)" % (
                "running" if self.app.poll() is None else "exited %s" % self.app.returncode)
        return "input lines seen: " + "; ".join(
            "last_action=%r %s" % (l.get("last_action"), _short(l)) for l in inputs[-limit:])


def _safe(predicate, line):
    try:
        return bool(predicate(line))
    except (KeyError, TypeError, IndexError, ValueError):
        return False


def _short(line):
    keys = ("gravity", "paused", "material", "views", "particles", "bodies", "screenshot")
    return "{" + ", ".join("%s=%r" % (k, line.get(k)) for k in keys if k in line) + "}"


# --------------------------------------------------------------------------- helpers


class Session:
    """What every step needs: the app, its status file, xdotool, dirs."""

    def __init__(self, app, status, xdo, workdir, shotdir):
        self.app, self.status, self.xdo = app, status, xdo
        self.workdir, self.shotdir = workdir, shotdir
        self.start_count = None  # particles when first paused, before any emission

    def press(self, key, predicate, timeout=INPUT_TIMEOUT):
        """Presses key and waits for an input line satisfying predicate.
        Returns (line or None, description of what was seen)."""
        since = self.status.mark()
        self.xdo.key(key)
        line = self.status.wait_for(predicate, since, timeout)
        return line, ("" if line else self.status.describe_since(since))

    def screenshot(self):
        """F12, then waits for the screenshot line and reads the PNG.
        Returns (image or None, path or None, reason)."""
        before = (self.status.last() or {}).get("screenshot")
        line, seen = self.press(
            "F12", lambda l: l.get("screenshot") and l["screenshot"] != before)
        if line is None:
            return None, None, "no input line with a new \"screenshot\" after F12; " + seen
        path = line["screenshot"]
        if not os.path.isabs(path):
            path = os.path.join(self.workdir, path)
        # The line may be written just before the file is complete: retry briefly.
        deadline, err = time.time() + 3.0, None
        while time.time() < deadline:
            try:
                return png.read_png(path), path, ""
            except (OSError, png.PngError, EOFError) as e:
                err = e
                time.sleep(0.2)
        return None, path, "cannot read screenshot %s: %s" % (path, err)


def near(a, b, tol=0.05):
    return abs(float(a) - float(b)) <= tol


def gravity_is(expected):
    return lambda l: near(l["gravity"][0], expected[0]) and near(l["gravity"][1], expected[1])


# --------------------------------------------------------------------------- checks


def check_start_picture(s, first):
    """a. Paused at start, the dam column fills the bottom-left of the tank and
    the top of the window has no fluid colour."""
    line, seen = s.press("p", lambda l: l["paused"] is True)
    if not check("a.pause", line, "P did not give \"paused\": true; " + seen):
        return
    s.start_count = line.get("particles")
    log("paused at sim_time %r (wall %r)" % (line.get("sim_time"), line.get("time")))
    img, path, reason = s.screenshot()
    if not check("a.screenshot", img, reason):
        return
    name_ok = (os.path.dirname(os.path.abspath(path)) == os.path.abspath(s.shotdir)
               and os.path.basename(path).startswith("ooze_") and path.endswith(".png"))
    check("a.screenshot_name", name_ok,
          "%s (expected --screenshot-dir %s/ooze_NNNN.png)" % (path, s.shotdir))
    w, h = img.width, img.height
    log("screenshot %s: %dx%d, %d channels" % (path, w, h, img.channels))
    # The column covers world x 0..1, y 0..1.2 of the 3x2 tank. Whether the
    # tank is fitted to the whole window or to the part left of the panel,
    # this window region lies inside the column (at t ~ 0).
    low = png.fraction_matching(img, 0.10 * w, 0.70 * h, 0.22 * w, 0.92 * h, png.is_fluid_blue)
    log("bottom-left region: %.1f%% fluid blue" % (100 * low))
    check("a.fluid_in_bottom_left", low > 0.5,
          "%.1f%% of the bottom-left region (x 10-22%%, y 70-92%%) is fluid blue, want > 50%%"
          " (sim_time %r)" % (100 * low, line.get("sim_time")))
    # The top 30% of the window, left of where the panel sits, must be dry.
    top = png.fraction_matching(img, 0, 0, 0.65 * w, 0.30 * h, png.is_fluid_blue)
    log("top region: %.2f%% fluid blue" % (100 * top))
    check("a.no_fluid_at_top", top < 0.01,
          "%.2f%% of the top region (y < 30%%, x < 65%%) is fluid blue, want < 1%%" % (100 * top))


def check_gravity(s):
    """b. Arrow keys point gravity; Space turns it off and back on."""
    g = GRAVITY
    for key, expected in (("Up", (0, g)), ("Left", (-g, 0)), ("Right", (g, 0)),
                          ("Down", (0, -g))):
        line, seen = s.press(key, gravity_is(expected))
        check("b.gravity_" + key.lower(), line,
              "want gravity %r after %s; %s" % (list(expected), key, seen))
    # Space off and on again, from Left so that "restored" is not the default.
    s.press("Left", gravity_is((-g, 0)))
    line, seen = s.press("space", gravity_is((0, 0)))
    check("b.space_off", line, "want gravity [0, 0] after Space; " + seen)
    line, seen = s.press("space", gravity_is((-g, 0)))
    check("b.space_restores", line,
          "want gravity back to [-9.81, 0] (the direction before) after a second Space; "
          + seen)
    s.press("Down", gravity_is((0, -g)))  # back to the scene's gravity


def check_material(s):
    """c. +/- (keypad, main row, shifted =) step the emit material and back."""
    m0 = s.status.last().get("material")
    for up, down in (("KP_Add", "KP_Subtract"), ("equal", "minus"), ("plus", "minus")):
        line, seen = s.press(up, lambda l: l["material"] != m0)
        if not check("c.material_next_" + up, line,
                     "material stayed %r after %s; %s" % (m0, up, seen)):
            continue
        log("%s: material %r -> %r" % (up, m0, line["material"]))
        line, seen = s.press(down, lambda l: l["material"] == m0)
        check("c.material_prev_" + down + "_after_" + up, line,
              "want material back to %r after %s; %s" % (m0, down, seen))


def let_fluid_move(s, seconds=1.0):
    """Resumes for a moment then pauses, so velocities are non-zero (the
    velocity arrows of fluid at rest would be invisible)."""
    s.press("p", lambda l: l["paused"] is False)
    time.sleep(seconds)
    line, _ = s.press("p", lambda l: l["paused"] is True)
    return line is not None


# How much of the tank region must change when a view is switched on. Density
# recolours the whole fluid; velocity adds sparse arrows on a coarse grid
# (about 0.8% of the tank region in the first app build), so its bar is lower.
VIEW_MIN_CHANGE = {"density": 0.02, "velocity": 0.003}
# Switching a view off again while paused must give back the same picture.
VIEW_OFF_MAX_CHANGE = 0.001


def tank_region(img):
    """Where the tank is drawn: left of the panel (x < 65%) and below the
    top-left status text (y > 10%), which changes from frame to frame (fps)."""
    return (0, 0.10 * img.height, 0.65 * img.width, img.height)


def compare(name, base, img, ok, want):
    """A check on the fraction of tank pixels that differ between two shots."""
    try:
        changed = png.fraction_differing(base, img, region=tank_region(base))
    except png.PngError as e:
        return check(name, False, str(e))
    log("%s: %.2f%% of the tank region's pixels changed" % (name, 100 * changed))
    return check(name, ok(changed), "%.2f%% of the tank region's pixels changed, want %s"
                 % (100 * changed, want))


def check_view(s, key, view, base_img):
    """d. key toggles view into "views" and changes the picture; a second key
    takes it out and gives back the picture before."""
    line, seen = s.press(key, lambda l: view in l["views"])
    if not check("d.%s_on" % view, line, "%r not in \"views\" after %s; %s" % (view, key, seen)):
        return
    img, path, reason = s.screenshot()
    if check("d.%s_screenshot" % view, img, reason) and base_img is not None:
        least = VIEW_MIN_CHANGE[view]
        compare("d.%s_changes_picture" % view, base_img, img, lambda f: f > least,
                "> %.1f%%" % (100 * least))
    line, seen = s.press(key, lambda l: view not in l["views"])
    if not check("d.%s_off" % view, line, "%r still in \"views\" after a second %s; %s"
                 % (view, key, seen)):
        return
    img, path, reason = s.screenshot()
    if check("d.%s_off_screenshot" % view, img, reason) and base_img is not None:
        compare("d.%s_off_restores_picture" % view, base_img, img,
                lambda f: f <= VIEW_OFF_MAX_CHANGE, "<= %.1f%%" % (100 * VIEW_OFF_MAX_CHANGE))


def check_views(s):
    if not check("d.paused_after_flow", let_fluid_move(s), "P/P around a 1 s run failed"):
        return
    base, _, reason = s.screenshot()
    check("d.base_screenshot", base, reason)
    check_view(s, "d", "density", base)
    check_view(s, "v", "velocity", base)


def check_emit(s):
    """e. Left drag inside the tank emits particles (unpaused)."""
    line, seen = s.press("p", lambda l: l["paused"] is False)
    if not check("e.resume", line, "P did not give \"paused\": false; " + seen):
        return
    before = s.status.last()["particles"]
    w, h = s.xdo.size()
    # Upper middle of the tank, above the fluid and left of the panel.
    x0, x1, y = 0.40 * w, 0.55 * w, 0.30 * h
    since = s.status.mark()
    s.xdo.move(x0, y)
    time.sleep(0.1)
    s.xdo.down(1)
    steps = 12
    for i in range(1, steps + 1):  # a drag is a series of motions
        s.xdo.move(x0 + (x1 - x0) * i / steps, y + 0.05 * h * (i % 2))
        time.sleep(0.06)
    time.sleep(0.3)
    s.xdo.up(1)
    line = s.status.wait_for(lambda l: l["particles"] > before, since)
    check("e.drag_emits", line, "particles did not rise above %d after a left drag; %s"
          % (before, s.status.describe_since(since)))
    if line:
        log("particles %d -> %d (last_action %r)" % (before, line["particles"],
                                                     line.get("last_action")))


def check_body(s):
    """f. B drops a box at the cursor."""
    before = s.status.last()["bodies"]
    w, h = s.xdo.size()
    s.xdo.move(0.50 * w, 0.25 * h)
    time.sleep(0.1)
    line, seen = s.press("b", lambda l: l["bodies"] == before + 1)
    check("f.box_added", line, "bodies did not go %d -> %d after B; %s"
          % (before, before + 1, seen))


def click(s, x, y, ctrl=False):
    s.xdo.move(x, y)
    time.sleep(0.15)
    if ctrl:
        s.xdo.run("keydown", "ctrl", check_rc=True)
    s.xdo.down(1)
    time.sleep(0.05)
    s.xdo.up(1)
    if ctrl:
        s.xdo.run("keyup", "ctrl", check_rc=True)
    time.sleep(0.3)


def check_panel_refuses_a_tiny_body(s):
    """h. A body size typed into the panel (Ctrl+click, 0.001 m, below Box2D's
    linear slop) is held to the scene's rule: B then says why in the panel
    and drops nothing, and the app goes on."""
    before = s.status.last()["bodies"]
    w, h = s.xdo.size()
    click(s, w - PANEL_LABEL_X, BODIES_HEADER_Y)
    type_into_slider(s, w - PANEL_SLIDER_X, BODY_SIZE_Y, "0.001")
    s.xdo.move(0.50 * w, 0.25 * h)
    time.sleep(0.1)
    line, seen = s.press("b", lambda l: "cannot drop the body" in l.get("panel_message", ""))
    check("h.tiny_body_refused", line,
          "no status line with the panel's refusal after B with a typed size of 0.001 m; %s"
          % seen)
    check("h.no_body_added", line is not None and line["bodies"] == before,
          "bodies went %d -> %s" % (before, line and line["bodies"]))
    check("h.app_still_running", s.app.poll() is None, "the app exited with %s" % s.app.poll())


def type_into_slider(s, x, y, text):
    """Ctrl+click a slider to edit it as text, type, and confirm with Enter
    (held over a frame: Dear ImGui 1.86 reads the keys' state once a frame,
    so a press and release between two frames would be missed)."""
    click(s, x, y, ctrl=True)
    s.xdo.run("type", "--delay", "60", "--", text, check_rc=True)
    s.xdo.run("keydown", "Return", check_rc=True)
    time.sleep(0.15)
    s.xdo.run("keyup", "Return", check_rc=True)
    time.sleep(0.3)


def check_panel_refuses_a_negative_density(s):
    """i. A material value typed into the panel is held to the scene's range:
    water's density typed as -5 is refused with a message, and the app goes
    on (it used to end in an uncaught std::invalid_argument)."""
    w, h = s.xdo.size()
    since = s.status.mark()
    click(s, w - PANEL_LABEL_X, MATERIALS_HEADER_Y)
    click(s, w - PANEL_LABEL_X, WATER_NODE_Y)
    type_into_slider(s, w - PANEL_SLIDER_X, WATER_DENSITY_Y, "-5")
    line = s.status.wait_for(lambda l: "density must be > 0" in l.get("panel_message", ""), since)
    check("i.negative_density_refused", line,
          "no status line with the refusal of water's density -5; %s"
          % s.status.describe_since(since))
    check("i.app_still_running", s.app.poll() is None, "the app exited with %s" % s.app.poll())


def check_reset(s, first, start_count):
    """g. R brings the particle count back to the start's, i.e. the first
    status line's (start_count: the count seen when paused at start, for
    the failure message)."""
    want = first["particles"]
    line, seen = s.press("r", lambda l: l["particles"] == want)
    check("g.reset_particles", line,
          "want particles %d (the first status line's) after R; the count when paused at start"
          " was %r; %s" % (want, start_count, seen))


def check_quit(s):
    """h. Esc quits with exit code 0."""
    s.xdo.key("Escape")
    try:
        rc = s.app.wait(timeout=5)
    except subprocess.TimeoutExpired:
        check("h.escape_quits", False, "still running 5 s after Esc")
        return
    check("h.escape_quits", rc == 0, "exit code %r after Esc, want 0" % rc)


def check_first_line(first):
    """The first status line already describes the loaded scene, with the
    spec's defaults (later checks compare against it, e.g. R's count)."""
    missing = [k for k in STATUS_FIELDS if k not in first]
    check("status.fields", not missing, "first status line lacks %s: %r" % (missing, first))
    problems = []
    if first.get("scene") != "dam_break":
        problems.append("scene %r, want dam_break" % first.get("scene"))
    if first.get("views") != ["surface"]:
        problems.append("views %r, want [\"surface\"]" % first.get("views"))
    if not (isinstance(first.get("particles"), int) and first["particles"] > 0):
        problems.append("particles %r, want > 0" % first.get("particles"))
    if not _safe(gravity_is((0, -GRAVITY)), first):
        problems.append("gravity %r, want [0, -9.81]" % first.get("gravity"))
    check("status.first_line_defaults", not problems,
          "; ".join(problems) + " -- in the first line %r" % first)


# --------------------------------------------------------------------------- main


def run_session(ooze, workdir, xvfb):
    shotdir = os.path.join(workdir, "shots")
    os.makedirs(shotdir)
    status_path = os.path.join(workdir, "status.jsonl")
    err = open(os.path.join(workdir, "app.stderr"), "w")
    app = subprocess.Popen([ooze, "view", "dam_break", "--status-file", status_path,
                            "--screenshot-dir", shotdir],
                           cwd=workdir, env=xvfb.env(), stdout=err, stderr=subprocess.STDOUT)
    status = StatusFile(status_path, app)
    xdo = Xdo(xvfb.env())
    s = Session(app, status, xdo, workdir, shotdir)
    try:
        first = status.wait_for(lambda l: True, 0, FIRST_LINE_TIMEOUT, events=None)
        if not check("start.first_status_line", first,
                     "no status line within %.0f s (app %s)" % (
                         FIRST_LINE_TIMEOUT, "running" if app.poll() is None
                         else "exited with %s" % app.returncode)):
            return
        check_first_line(first)
        if not check("start.window_found", xdo.find_window(app),
                     "no visible window with class ooze or name Ooze"):
            return
        xdo.focus()
        # Each step leaves the app as the next expects it (paused, gravity down...).
        for step in (lambda: check_start_picture(s, first), lambda: check_gravity(s),
                     lambda: check_material(s), lambda: check_views(s),
                     lambda: check_emit(s), lambda: check_body(s),
                     lambda: check_panel_refuses_a_tiny_body(s),
                     lambda: check_panel_refuses_a_negative_density(s),
                     lambda: check_reset(s, first, s.start_count), lambda: check_quit(s)):
            if app.poll() is not None:
                check("app.still_running", False,
                      "the app exited early with code %r" % app.returncode)
                return
            step()
        status.poll()
        check("status.valid_json", not status.bad_lines,
              "%d status lines are not JSON objects, e.g. %r"
              % (len(status.bad_lines), status.bad_lines[:2]))
    finally:
        if app.poll() is None:
            app.terminate()
            try:
                app.wait(timeout=5)
            except subprocess.TimeoutExpired:
                app.kill()
                app.wait()
        err.close()


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    ooze = os.path.abspath(sys.argv[1])
    for tool in ("Xvfb", "xdotool"):
        if shutil.which(tool) is None:
            print("SKIP: %s is not installed" % tool)
            return SKIP
    if not os.access(ooze, os.X_OK):
        print("FAIL: %s is not an executable" % ooze)
        return 1

    # Turn SIGTERM/SIGHUP into an exception so the finally blocks stop Xvfb.
    def on_signal(signum, _frame):
        raise SystemExit(128 + signum)
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGHUP, on_signal)

    workdir = tempfile.mkdtemp(prefix="ooze_sandbox_test_")
    xvfb = Xvfb(workdir)
    try:
        display = xvfb.start()
        log("Xvfb on %s, work dir %s" % (display, workdir))
        run_session(ooze, workdir, xvfb)
    except Exception as e:  # a crash of the driver is a failure, not a pass
        check("driver", False, "%s: %s" % (type(e).__name__, e))
    finally:
        xvfb.stop()
        xvfb.logfile.close()

    failed = [name for name, ok, _ in results if not ok]
    print("\n%d checks, %d failed%s" % (len(results), len(failed),
                                         (": " + ", ".join(failed)) if failed else ""))
    if failed:
        print("---- app output (%s) ----" % os.path.join(workdir, "app.stderr"))
        try:
            with open(os.path.join(workdir, "app.stderr"), errors="replace") as f:
                print(f.read()[-20000:])
        except OSError:
            pass
        print("---- kept %s for inspection ----" % workdir)
        return 1
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
