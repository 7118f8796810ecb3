#!/usr/bin/env python3
"""Checks the headless renderer, `ooze render`, with no display at all.

usage: /usr/bin/python3 tests/gui/render_test.py PATH_TO_OOZE

It runs in a temporary directory with DISPLAY and WAYLAND_DISPLAY removed, so
a renderer that needs a window server fails here. Exit status: 0 all checks
passed, 1 some check failed, 77 skipped (ffmpeg or ffprobe is not installed).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import png  # noqa: E402  (needs the sys.path line above)

SKIP = 77
RENDER_TIMEOUT = 600  # seconds; a 2 s 720p video on a slow software GL
USAGE_TIMEOUT = 30

results = []  # (name, passed, reason)


def check(name, passed, reason=""):
    """Records and prints one named check; reason (printed only on failure)
    says what was expected and what happened."""
    passed = bool(passed)
    results.append((name, passed, reason))
    if passed:
        print("PASS  " + name, flush=True)
    else:
        print("FAIL  %s  -- %s" % (name, reason or "(no reason given)"), flush=True)
    return passed


def log(msg):
    print("      " + msg, flush=True)


def headless_env():
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    return env


def run(cmd, cwd, timeout):
    """Runs cmd; returns (exit code or None on timeout, combined output)."""
    try:
        r = subprocess.run(cmd, cwd=cwd, env=headless_env(), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=timeout)
        return r.returncode, r.stdout.decode("utf-8", "replace")
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode("utf-8", "replace")
        return None, out + "\n(killed after %d s)" % timeout


def tail(text, n=1500):
    text = text.strip()
    return ("..." + text[-n:]) if len(text) > n else text


def frame_names(count):
    return ["frame_%06d.png" % i for i in range(count)]


# --------------------------------------------------------------------------- checks


def check_video(ooze, tmp):
    """a. --video: an H.264 MP4 with exactly round(S*fps) frames at the default size."""
    video = os.path.join(tmp, "x.mp4")
    rc, out = run([ooze, "render", "dam_break", "--seconds", "2", "--video", video, "--quiet"],
                  tmp, RENDER_TIMEOUT)
    if not check("a.video_exit_0", rc == 0, "exit %r: %s" % (rc, tail(out))):
        return
    if not check("a.video_written", os.path.isfile(video) and os.path.getsize(video) > 0,
                 "%s missing or empty" % video):
        return
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                        "-show_entries", "stream=nb_read_frames,width,height,codec_name",
                        "-of", "json", video], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=120)
    try:
        stream = json.loads(r.stdout)["streams"][0]
    except (ValueError, KeyError, IndexError):
        check("a.video_probe", False, "ffprobe could not read %s: %s" % (video, r.stderr))
        return
    log("ffprobe: %r" % stream)
    frames = int(stream.get("nb_read_frames", -1))
    check("a.video_120_frames", frames == 120, "%d frames, want 120 (2 s at 60 fps)" % frames)
    size = (stream.get("width"), stream.get("height"))
    check("a.video_1280x720", size == (1280, 720), "size %r, want (1280, 720)" % (size,))
    check("a.video_h264", stream.get("codec_name") == "h264",
          "codec %r, want h264" % stream.get("codec_name"))


def render_frames(ooze, tmp, name, view=None, seconds="0.5"):
    """Renders 640x360 frames at 10 fps into tmp/name; returns (exit code, output, dir)."""
    out_dir = os.path.join(tmp, name)
    cmd = [ooze, "render", "dam_break", "--seconds", seconds, "--fps", "10",
           "--size", "640x360", "--frames", out_dir, "--quiet"]
    if view:
        cmd += ["--view", view]
    rc, out = run(cmd, tmp, RENDER_TIMEOUT)
    return rc, out, out_dir


def read_frames(out_dir, count, prefix):
    """Reads frame_000000.png.. ; a check per problem. Returns the images or None."""
    present = sorted(f for f in os.listdir(out_dir) if f.endswith(".png")) \
        if os.path.isdir(out_dir) else []
    if not check(prefix + "frame_files", present == frame_names(count),
                 "files %r, want %r" % (present, frame_names(count))):
        return None
    images = []
    for name in present:
        try:
            images.append(png.read_png(os.path.join(out_dir, name)))
        except (OSError, png.PngError) as e:
            check(prefix + "frames_readable", False, "%s: %s" % (name, e))
            return None
    return images


def check_frames(ooze, tmp):
    """b. --frames: five 640x360 PNGs that show the water. Returns the images."""
    rc, out, out_dir = render_frames(ooze, tmp, "surface")
    if not check("b.frames_exit_0", rc == 0, "exit %r: %s" % (rc, tail(out))):
        return None
    images = read_frames(out_dir, 5, "b.")
    if images is None:
        return None
    for i, img in enumerate(images):
        name = frame_names(5)[i]
        if not check("b.%s_640x360" % name, (img.width, img.height) == (640, 360),
                     "%dx%d, want 640x360" % (img.width, img.height)):
            continue
        colours = png.distinct_colours(img, limit=3)
        blue = png.fraction_matching(img, 0, 0, img.width, img.height, png.is_fluid_blue)
        log("%s: %s colours, %.1f%% fluid blue" % (name, "3+" if colours >= 3 else colours,
                                                    100 * blue))
        check("b.%s_not_blank" % name, colours > 2 and blue > 0.01,
              "%d distinct colours (want > 2), %.2f%% fluid-blue pixels (want > 1%%)"
              % (colours, 100 * blue))
    # The first frame is drawn like the others: the same background beside the
    # tank, and about as much water (the column has barely moved by 0.1 s). It
    # once read back the renderer's half-size field instead: black, the water
    # small and cyan, no caption.
    first, second = images[0], images[1]
    side = (5, first.height // 2)
    check("b.first_frame_background", png.pixel(first, *side) == png.pixel(second, *side),
          "pixel %s: %s in frame 0, %s in frame 1" % (side, png.pixel(first, *side),
                                                      png.pixel(second, *side)))
    blue = [png.fraction_matching(img, 0, 0, img.width, img.height, png.is_fluid_blue)
            for img in (first, second)]
    check("b.first_frame_water", abs(blue[0] - blue[1]) < 0.2 * blue[1],
          "fluid-blue fraction %.3f in frame 0, %.3f in frame 1" % tuple(blue))
    return images


def check_xvfb_fallback(ooze, tmp, surface):
    """e. Without EGL (forced by OOZE_RENDER_NO_EGL=1) the command starts its own
    Xvfb: the same frames as with EGL (both are Mesa's llvmpipe), and no Xvfb
    left behind."""
    if shutil.which("Xvfb") is None:
        log("e. skipped: Xvfb is not installed")
        return
    before = set(os.listdir("/tmp/.X11-unix")) if os.path.isdir("/tmp/.X11-unix") else set()
    out_dir = os.path.join(tmp, "xvfb")
    env = headless_env()
    env["OOZE_RENDER_NO_EGL"] = "1"
    r = subprocess.run([ooze, "render", "dam_break", "--seconds", "0.5", "--fps", "10",
                        "--size", "640x360", "--frames", out_dir],
                       cwd=tmp, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=RENDER_TIMEOUT)
    out = r.stdout.decode("utf-8", "replace")
    if not check("e.xvfb_fallback_exit_0", r.returncode == 0 and "Xvfb" in out,
                 "exit %r: %s" % (r.returncode, tail(out))):
        return
    images = read_frames(out_dir, 5, "e.")
    if images and surface:
        changed = png.fraction_differing(images[-1], surface[-1])
        check("e.xvfb_frames_match_egl", changed < 0.02,
              "%.2f%% of pixels differ from the EGL frame" % (100 * changed))
    time.sleep(0.5)
    after = set(os.listdir("/tmp/.X11-unix")) if os.path.isdir("/tmp/.X11-unix") else set()
    check("e.xvfb_stopped", after <= before, "sockets left behind: %r" % sorted(after - before))


def check_density_view(ooze, tmp, surface):
    """c. --view density draws something else than the surface for the same times."""
    rc, out, out_dir = render_frames(ooze, tmp, "density", view="density")
    if not check("c.density_exit_0", rc == 0, "exit %r: %s" % (rc, tail(out))):
        return
    density = read_frames(out_dir, 5, "c.")
    if density is None or surface is None:
        return
    for name, a, b in zip(frame_names(5), surface, density):
        try:
            changed = png.fraction_differing(a, b)
        except png.PngError as e:
            check("c.%s_differs" % name, False, str(e))
            continue
        log("%s: %.1f%% of pixels differ between surface and density" % (name, 100 * changed))
        check("c.%s_differs" % name, changed > 0.01,
              "only %.2f%% of pixels differ from the surface view, want > 1%%" % (100 * changed))


def check_all_views_accepted(ooze, tmp):
    """Every view the spec names renders (one frame each, to stay cheap)."""
    for view in ("surface", "particles", "density", "velocity"):
        rc, out, out_dir = render_frames(ooze, tmp, "one_" + view, view=view, seconds="0.1")
        if check("c.view_%s_exit_0" % view, rc == 0, "exit %r: %s" % (rc, tail(out))):
            read_frames(out_dir, 1, "c.view_%s_" % view)


def check_bad_usage(ooze, tmp):
    """d. Bad flags and unknown scenes exit 2 (each command is otherwise valid)."""
    frames = os.path.join(tmp, "bad")
    cases = (
        ("neither_video_nor_frames", ["dam_break", "--seconds", "1"]),
        ("bad_size", ["dam_break", "--seconds", "1", "--size", "12x", "--frames", frames]),
        ("bad_view", ["dam_break", "--seconds", "1", "--view", "nonsense", "--frames", frames]),
        ("unknown_scene", ["no_such_scene_xyz", "--seconds", "1", "--frames", frames]),
    )
    for name, args in cases:
        rc, out = run([ooze, "render"] + args, tmp, USAGE_TIMEOUT)
        check("d.%s_exit_2" % name, rc == 2,
              "`ooze render %s` exited %r, want 2: %s" % (" ".join(args), rc, tail(out, 400)))


def check_view_needs_display(ooze, tmp):
    """The spec: `ooze view` without $DISPLAY exits 2 with a message."""
    rc, out = run([ooze, "view", "dam_break"], tmp, USAGE_TIMEOUT)
    # The message must be about the display: a parse error ("view" unknown)
    # also exits 2 and must not pass for this.
    check("view_without_display_exit_2", rc == 2 and "display" in out.lower(),
          "exit %r, output %r; want 2 and a message about DISPLAY" % (rc, tail(out, 400)))


# --------------------------------------------------------------------------- main


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    ooze = os.path.abspath(sys.argv[1])
    for tool in ("ffmpeg", "ffprobe"):
        if shutil.which(tool) is None:
            print("SKIP: %s is not installed" % tool)
            return SKIP
    if not os.access(ooze, os.X_OK):
        print("FAIL: %s is not an executable" % ooze)
        return 1

    tmp = tempfile.mkdtemp(prefix="ooze_render_test_")
    log("work dir %s" % tmp)
    try:
        check_bad_usage(ooze, tmp)  # cheap ones first
        check_view_needs_display(ooze, tmp)
        surface = check_frames(ooze, tmp)
        check_density_view(ooze, tmp, surface)
        check_xvfb_fallback(ooze, tmp, surface)
        check_all_views_accepted(ooze, tmp)
        check_video(ooze, tmp)
    except Exception as e:  # a crash of the driver is a failure, not a pass
        check("driver", False, "%s: %s" % (type(e).__name__, e))

    failed = [name for name, ok, _ in results if not ok]
    print("\n%d checks, %d failed%s" % (len(results), len(failed),
                                         (": " + ", ".join(failed)) if failed else ""))
    if failed:
        print("---- kept %s for inspection ----" % tmp)
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
