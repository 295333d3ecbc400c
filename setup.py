"""Build hook: ship the top-level ``configs/`` inside the wheel as ``tailright/configs``.

All metadata lives in ``pyproject.toml``. The profiles stay at the repository's top
level (``configs/``, where people look for them and where issue 2 put them); a
non-editable install (``pip install .``) copies them into the package so that
``tailright.profiles.load.shipped_configs_dir()`` finds them without the source tree.
An editable install (``pip install -e .``) copies nothing: the loader falls back to
the repository's ``configs/``.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithConfigs(build_py):
    """``build_py`` that also copies ``configs/**/*.yaml`` to ``<build>/tailright/configs``."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        root = Path(__file__).resolve().parent / "configs"
        target = Path(self.build_lib) / "tailright" / "configs"
        for source in sorted(root.rglob("*.y*ml")):
            destination = target / source.relative_to(root)
            self.mkpath(str(destination.parent))
            self.copy_file(str(source), str(destination))


setup(cmdclass={"build_py": BuildPyWithConfigs})
