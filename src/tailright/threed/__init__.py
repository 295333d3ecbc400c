"""The robot in 3D on MuJoCo: an adapter from the profiles to an MJCF model, run by MuJoCo's engine.

The planar core (:mod:`tailright.physics`) stays the one place of the planar physics; nothing here copies its
equations. :mod:`~tailright.threed.geometry` resolves the 3D geometry of a robot (its profile's 3D keys, or
stated defaults), :mod:`~tailright.threed.mjcf` writes the MJCF, :mod:`~tailright.threed.simulate` runs it and
reads the same outcome names off the body's roll. Needs the ``3d`` extra (``pip install 'tailright[3d]'``).
"""
