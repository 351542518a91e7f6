"""Python packaging of g500_onshore, for catkin (catkin_python_setup) and for pip.

In a catkin workspace, catkin_pkg reads package.xml; elsewhere (``pip install -e .`` into the
project's virtual environment) plain setuptools installs the package and the ``g500`` command.
"""
from setuptools import find_packages, setup

kwargs = dict(
    packages=find_packages(where="src"),     # every package under src/ (sub-packages too)
    package_dir={"": "src"},
    package_data={"g500_onshore.interfaces": ["msg/*.msg"]},
)

try:
    from catkin_pkg.python_setup import generate_distutils_setup
except ImportError:  # pragma: no cover - outside ROS
    kwargs.update(name="g500_onshore", version="0.1.0")
else:
    kwargs = generate_distutils_setup(**kwargs)

kwargs["entry_points"] = {"console_scripts": ["g500 = g500_onshore.cli:main"]}
setup(**kwargs)
