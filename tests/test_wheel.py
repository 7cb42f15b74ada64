"""The wheel is the whole package: built from the sources, installed into a fresh venv with no
source tree in reach, it imports, builds every registered env (MJCF, reference clips are package
data) and runs a short rollout, single and batched."""

import shutil
import subprocess
import sys
import sysconfig
import textwrap
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHECK = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    import numpy as np
    import mushroom_loco
    from mushroom_loco.environments import LocoEnv, environment_names
    from mushroom_loco.environments.core.batched import BatchedLocoEnv

    venv = Path(sys.argv[1]).resolve()
    assert venv in Path(mushroom_loco.__file__).resolve().parents, mushroom_loco.__file__
    names = environment_names()
    for name in names:
        env = LocoEnv.make(name, seed=0)
        env.reset()
        for _ in range(3):
            env.step(np.zeros(env.info.action_space.shape))
    batched = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, n_threads=1)
    batched.reset()
    batched.step(np.zeros((2, 12)))
    print("ok", mushroom_loco.__version__, len(names))
    """
)


def test_the_wheel_installs_and_runs_in_a_fresh_venv(tmp_path):
    source = tmp_path / "src"  # a copy: the build leaves build/ and egg-info beside the sources
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "*.pyc")
    shutil.copytree(ROOT / "mushroom_loco", source / "mushroom_loco", ignore=ignore)
    for name in ("setup.py", "setup.cfg", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    dist = tmp_path / "dist"
    build = [sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(dist), str(source)]
    done = subprocess.run(build, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (wheel,) = dist.glob("mushroom_loco-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for data in ("robots/go2/go2.xml", "robots/a1/a1.xml", "robots/go2/reference/trot.npz", "py.typed"):
        assert f"mushroom_loco/{data}" in names, data
    assert any(name.endswith("LICENSE") for name in names)

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    install = [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", str(wheel)]
    done = subprocess.run(install, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    # dependencies from this venv (a fresh download would need the network); its .pth files, among
    # them the editable install of the source tree, are not read through this path
    purelib = Path(sysconfig.get_paths()["purelib"])
    site = Path(
        subprocess.check_output(
            [str(python), "-c", "import site; print(site.getsitepackages()[0])"], text=True
        ).strip()
    )
    (site / "dependencies.pth").write_text(f"{purelib}\n")
    run = subprocess.run(
        [str(python), "-c", CHECK, str(venv)], capture_output=True, text=True, timeout=600, cwd=tmp_path
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert run.stdout.strip().splitlines()[-1].startswith("ok")
