"""The front door: a plain install's commands, the error prefix, import and --help weight, the
JIT note, the setup script."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# a plain `pip install varteng` has no [editor] extra: the import system finds no imgui_bundle and
# no matplotlib (this hides the installed ones from the child process's import system)
HIDE = """
import sys, importlib.abc
class Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('imgui_bundle', 'matplotlib'):
            raise ModuleNotFoundError(f"No module named '{name}'", name=name)
        return None
sys.meta_path.insert(0, Hide())
from varteng.cli import main
sys.exit(main(sys.argv[1:]))
"""


def varteng_cli(*args: str, hide_extras: bool = False, env: dict | None = None) -> subprocess.CompletedProcess:
    code = HIDE if hide_extras else "import sys; from varteng.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=300,
                          env={**os.environ, **(env or {})}, cwd=ROOT)


@pytest.mark.parametrize("cmd", [["edit", "--screenshot", "x.png"], ["plot", "-o", "x.png"]])
def test_a_plain_install_says_which_extra_a_command_needs(cmd, tmp_path):
    r = varteng_cli(*cmd[:-1], str(tmp_path / cmd[-1]), hide_extras=True)
    assert r.returncode == 1, r.stderr
    assert r.stderr.startswith("varteng: error: install varteng[editor] for this command"), r.stderr
    assert "Traceback" not in r.stderr


def test_import_varteng_loads_nothing_heavy():
    code = ("import sys, varteng; heavy = [m for m in ('numpy', 'lxml', 'numba', 'varteng.runtime', "
            "'varteng.scene', 'moderngl') if m in sys.modules]; print(heavy)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.strip() == "[]", r.stdout + r.stderr
    code = "import sys; import varteng; varteng.humanoid; print('numpy' in sys.modules, varteng.Player.__name__)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.split() == ["True", "Player"], r.stdout + r.stderr
    import varteng

    assert varteng.ik.solve is not None and "Player" in dir(varteng)
    with pytest.raises(AttributeError):
        varteng.no_such_name  # noqa: B018


def test_help_loads_no_heavy_module():
    code = ("import sys\nfrom varteng.cli import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "print([m for m in sys.modules if m in ('numpy', 'lxml', 'numba', 'varteng.runtime', 'varteng.scene')"
            " or m.startswith('varteng.commands.')])")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.strip().splitlines()[-1] == "[]", r.stdout + r.stderr


def test_the_first_jit_compile_says_so(tmp_path):
    # varteng's kernel modules install the note on import; a fresh cache folder makes the next
    # compile a real one (a small kernel, so the test does not spend a minute compiling FK)
    code = ("import numba, varteng.scene._fk_jit, varteng.runtime._tick_jit\n"
            "@numba.njit(cache=True)\ndef f(x):\n    return x + 1\n"
            "assert f(1) == 2")
    script = tmp_path / "k.py"
    script.write_text(code)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env.pop("VARTENG_QUIET_JIT", None)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600, env=env)
    assert r.returncode == 0, r.stderr
    assert "varteng: compiling JIT kernels (first run only, cached afterwards): 0 done, f..." in r.stderr, r.stderr
    assert "varteng: compiled 1 JIT kernel(s) in" in r.stderr
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600, env=env)
    assert r.returncode == 0 and "compiling" not in r.stderr, r.stderr  # from the cache: nothing to say


@pytest.mark.parametrize("args, pattern", [
    (["info", "EMPTY"], "EMPTY: file is empty"),
    (["info", "MISSING"], "MISSING: no such file"),
    (["validate", "EMPTY"], "EMPTY: file is empty"),
    (["bake", "humanoid", "EMPTY", "-o", "OUT.npz", "--fps", "30"], "EMPTY: file is empty"),
    (["render", "EMPTY", "-o", "OUT.png"], "EMPTY: file is empty"),
    (["convert", "EMPTY", "-o", "OUT.xml"], "EMPTY: file is empty"),
    (["info", "/dev/zero"], "/dev/zero: is not a regular file"),
    (["validate", "BIG"], "BIG: file is 64.0 MiB, more than the 64.0 MiB allowed for XML files"),
])
def test_every_user_error_has_the_prefix_and_names_the_file(tmp_path, args, pattern):
    empty = tmp_path / "empty.xml"
    empty.write_bytes(b"")
    big = tmp_path / "big.xml"
    with open(big, "wb") as f:
        f.truncate(64 * 1024 * 1024 + 1)
    names = {"EMPTY": str(empty), "MISSING": str(tmp_path / "missing.xml"), "BIG": str(big),
             "OUT.npz": str(tmp_path / "o.npz"), "OUT.png": str(tmp_path / "o.png"), "OUT.xml": str(tmp_path / "o.xml")}
    r = varteng_cli(*[names.get(a, a) for a in args])
    want = pattern
    for k, v in names.items():
        want = want.replace(k, v)
    assert r.returncode == 1, r.stdout + r.stderr
    assert f"varteng: error: {want}" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_setup_script_installs_nothing_here_and_names_what_is_missing():
    script = ROOT / "tools" / "setup.sh"
    r = subprocess.run(["sh", str(script), "test"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr  # this machine has every package
    env = {**os.environ, "VARTENG_SETUP_EXTRA": "varteng-no-such-package", "VARTENG_SETUP_NO_INSTALL": "1"}
    r = subprocess.run(["sh", str(script), "demo"], capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 1
    assert "sudo apt-get install -y --no-install-recommends varteng-no-such-package" in r.stderr, r.stderr
    assert subprocess.run(["sh", str(script), "nonsense"], capture_output=True).returncode == 2
    makefile = (ROOT / "Makefile").read_text()
    assert "tools/setup.sh test" in makefile and "tools/setup.sh demo" in makefile


def test_a_reader_that_leaves_early_gets_no_traceback():
    """``varteng info humanoid | head -1``: once the reader has gone, the command stops quietly."""
    r, w = os.pipe()
    os.close(r)  # the reader is gone before the first line is written
    p = subprocess.run([sys.executable, "-m", "varteng", "info", "humanoid"], stdout=w, stderr=subprocess.PIPE,
                       text=True, timeout=60)
    os.close(w)
    assert p.returncode == 1 and "Traceback" not in p.stderr and "BrokenPipe" not in p.stderr, p.stderr
