"""mushroom_loco: imitation learning of legged locomotion in MuJoCo, on top of mushroom-rl."""

import re
from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).parent
# one source for the version: mushroom_loco/__init__.py
VERSION = re.search(r'^__version__ = "([^"]+)"', (HERE / "mushroom_loco" / "__init__.py").read_text(), re.M)[
    1
]

setup(
    name="mushroom_loco",
    version=VERSION,
    license="MIT",
    license_files=["LICENSE"],
    description="Imitation learning of legged locomotion (Unitree A1, Go2, G1) in MuJoCo on mushroom-rl",
    long_description=(HERE / "README.md").read_text(encoding="utf-8"),
    long_description_content_type="text/markdown",
    python_requires=">=3.10",
    packages=find_packages(include=["mushroom_loco", "mushroom_loco.*"]),
    package_data={
        "mushroom_loco": [
            "py.typed",
            "robots/*/*.xml",
            # converted reference motions and their licence note (robots/go2/reference/README.md)
            "robots/*/reference/*.npz",
            "robots/*/reference/README.md",
            "robots/*/reference/LICENSE",
            # the model zoo: deployment weights, cards and start states (mushroom_loco.zoo)
            "zoo/policies/*.pt",
            "zoo/policies/*.json",
            "zoo/policies/*.npz",
        ]
    },
    include_package_data=True,
    entry_points={"console_scripts": ["mushroom-loco = mushroom_loco.cli.main:main"]},
    install_requires=[
        "mushroom-rl==1.10.1",  # 1.10.2 pins old torch and numpy exactly
        "mujoco>=3.2,<5",
        "torch>=2.2",
        "numpy>=1.26",
        "scipy>=1.11",
        "pybullet>=3.2.6",
        "tqdm>=4.66",
        "experiment-launcher>=3.3",
        "matplotlib>=3.8",
        "osqp>=0.6.5",
        "imageio>=2.34",
        "imageio-ffmpeg>=0.5",
        "tensorboardX>=2.6",
        # deployment: a policy as an ONNX file, run by onnxruntime without torch
        "onnx>=1.16",
        "onnxruntime>=1.18",
    ],
    extras_require={
        # Gymnasium adapters (mushroom_loco.adapters); Stable-Baselines3 only for its smoke test
        "gymnasium": ["gymnasium>=1.0"],
        # the warp physics backend (environments.core.warp_physics): MuJoCo Warp on CUDA or Warp's CPU
        "warp": ["mujoco-warp==4.0.0", "warp-lang>=1.15"],
        "dev": ["pytest>=8", "ruff>=0.5", "gymnasium>=1.0", "stable-baselines3>=2.3", "build>=1.2"],
    },
)
