"""Python packaging of g500_onshore, for catkin (catkin_python_setup) and for pip.

In a catkin workspace, catkin_pkg reads package.xml; elsewhere (``pip install -e .`` into the
project's virtual environment) plain setuptools installs the package and the ``g500`` command.
"""
from setuptools import setup

kwargs = dict(
    packages=[
        "g500_onshore",
        "g500_onshore.interfaces",
        "g500_onshore.params",
        "g500_onshore.vehicle",
        "g500_onshore.gnc",
        "g500_onshore.trials",
        "g500_onshore.trials.campaign",
        "g500_onshore.ros",
        "g500_onshore.cli",
        "g500_onshore.bench",
    ],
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
