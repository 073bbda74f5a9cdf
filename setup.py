"""The compiled part of the package (everything else is in pyproject.toml): the group-move
search of orthogonal assemblies, C against the Python API only, built by ``pip install``."""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "assemblyplan.planners.movekernel",
            sources=["src/assemblyplan/planners/movekernel.c"],
            extra_compile_args=["-O2"],
        )
    ]
)
