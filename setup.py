"""Build hook that only fills a gap in setuptools' editable installs; all metadata is in
pyproject.toml.

``pip install -e .`` builds an editable wheel with setuptools' ``editable_wheel`` command, which
installs the ``[tool.setuptools.data-files]`` (the ament index markers, ``share/<pkg>/package.xml``
and the ``lib/<pkg>/`` executables, see resource/README.md) only if the distribution answers
``has_data()``. setuptools' Distribution has ``has_data_files()`` but no ``has_data()``, so those
files were silently left out of editable installs (regular wheels have them). This adds the
method, through the standard ``distclass`` hook.
"""

from setuptools import setup
from setuptools.dist import Distribution


class _Distribution(Distribution):
    def has_data(self) -> bool:
        return bool(self.has_data_files())


setup(distclass=_Distribution)
