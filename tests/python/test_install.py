"""`cmake --install` puts the package where its Python finds it."""

import os
import pathlib
import subprocess
import sys


def test_the_installed_package_imports_from_the_prefix(tmp_path):
    build = os.environ["OOZE_BUILD_DIR"]
    subprocess.run([os.environ["OOZE_CMAKE"], "--install", build, "--prefix", str(tmp_path)],
                   check=True, stdout=subprocess.DEVNULL)
    site = tmp_path / os.environ["OOZE_PYTHON_INSTALL_DIR"]
    assert (site / "ooze" / "__init__.py").is_file()
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run(
        [sys.executable, "-c",
         "import ooze; w = ooze.World(ooze.load_scene('dam_break')); w.step();"
         "print(ooze.__file__, len(w))"],
        env=env, check=True, capture_output=True, text=True, cwd=tmp_path).stdout.split()
    assert pathlib.Path(out[0]).is_relative_to(site)
    assert int(out[1]) > 0
