"""The two maps T of the unit cube onto the unit sphere that the network's input can take
(``adaptation.input_map``):

- ``sct`` (the default): the reference library's. abr_control's ``scale_inputs`` uses
  the spherical transform of the nengolib copy it vendors, the inverse-transform method
  (Fang and Wang 1994, sections 1.5.2-1.5.3), which equals nengo's
  ``ScatteredHypersphere.spherical_transform_sct``. With d = n cube coordinates, for
  j = 0 ... d-1, k = d - j (the sphere's remaining dimensions):

      r_j = c_j if c_j < 1/2 else 1 - c_j
      z_j = I^-1(k / 2, 1/2; 2 r_j)            (inverse regularized incomplete beta)
      t_j = arcsin(sqrt(z_j)) / pi,  t_j <- 1 - t_j where c_j >= 1/2
      a_j = pi t_j (j < d-1),  a_(d-1) = 2 pi t_(d-1)
      y_0 = cos a_0,  y_i = sin a_0 ... sin a_(i-1) cos a_i,  y_d = sin a_0 ... sin a_(d-1)

  :func:`sct_map` evaluates it in compiled code; I^-1 is scipy's own ``betaincinv``
  (called through ``scipy.special.cython_special``, so the values are scipy's to the
  bit), sin, cos, arcsin and sqrt the C library's. ``tests/adaptation/test_scaling.py`` checks it
  against nengo's function and against the reference's outputs
  (``tests/data/abr_control/scaling.npz``).
- ``tfww``: nengo's ``spherical_transform_tfww`` (Fang and Wang, section 4.3), not the
  reference's; the two differ by up to 1.9 per coordinate on the same cube point. It
  stays for the records made with it.
  :meth:`~neuroarm.adaptation.scaling.InputScaling.__call__` evaluates it bit for bit
  as nengo does for the odd sphere dimension n + 1 that [q, dq] gives: the powers with
  one ``np.power`` call (numpy's SIMD power differs from the C library's in the last
  bit for ~6% of arguments), the rest compiled. With m = n / 2:

      g_m = 1,  g_j = g_(j+1) c_(j-1)^(2 / (2j + 1))  (j = m-1 ... 1),  g_0 = 0
      d_k = sqrt(g_(k+1) - g_k),  phi = c_(m-1 ...),  phi_k <- 2 pi phi_k (k >= 1)
      y_0 = d_0 (1 - 2 phi_0),  (y_1, y_2) = 2 d_0 sqrt(phi_0 (1 - phi_0)) (cos, sin)(phi_1)
      (y_(2k+1), y_(2k+2)) = d_k (cos, sin)(phi_(k+1))   (k = 1 ... m-1)
"""

from __future__ import annotations

import ctypes
import math

import numba
import numpy as np
from numba.extending import get_cython_function_address

from neuroarm.checks import Param, one_of

TWO_PI = 2 * np.pi  # nengo's factor of the angles phi_k, k >= 1


SCT = "sct"


TFWW = "tfww"


INPUT_MAPS = (SCT, TFWW)


INPUT_MAP = one_of(INPUT_MAPS)
INPUT_MAP_PARAM = Param(SCT, INPUT_MAP, "the map of the scaled joint state onto the sphere: "
                        "sct (the reference library's, nengo's spherical_transform_sct) or "
                        "tfww (the records made before it was corrected)")  # fmt: skip


# scipy's betaincinv(a, b, y) for doubles, as compiled code can call it; the last argument
# is Cython's skip-dispatch flag. Compiled code takes it as an argument: its address
# differs per process, so a function that named it would not be cacheable on disk.
BETAINCINV = ctypes.CFUNCTYPE(
    ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int
)(get_cython_function_address("scipy.special.cython_special", "__pyx_fuse_0betaincinv"))


@numba.njit(cache=True)
def sct_map(cube, sphere, betaincinv):
    """nengo's ``spherical_transform_sct`` of one point (see the module docstring): the
    inverse-transform coordinates, then the spherical coordinate transform.
    ``betaincinv``: :data:`BETAINCINV`, passed in so that the compiled code is cached on
    disk (its address is an argument, not a constant of the code)."""
    d = len(cube)
    sines = 1.0
    for j in range(d):
        c = cube[j]
        reflected = c if c < 0.5 else 1.0 - c
        z = betaincinv((d - j) / 2.0, 0.5, 2.0 * reflected, 0)
        t = math.asin(math.sqrt(z)) / math.pi
        if c >= 0.5:
            t = 1.0 - t
        angle = (2.0 if j == d - 1 else 1.0) * math.pi * t
        sphere[j] = sines * math.cos(angle)
        sines *= math.sin(angle)
    sphere[d] = sines


@numba.njit(cache=True)
def tfww_odd(cube, powers, sphere):
    """nengo's ``spherical_transform_tfww`` of one point for odd s = len(cube) + 1,
    given powers[j - 1] = cube[j - 1] ** (2 / (2j + 1)); see the module docstring."""
    m = len(cube) // 2
    g = np.empty(m + 1)
    g[m] = 1.0
    for j in range(m - 1, 0, -1):
        g[j] = g[j + 1] * powers[j - 1]
    g[0] = 0.0
    d = np.empty(m)
    for k in range(m):
        d[k] = math.sqrt(g[k + 1] - g[k])
    phi0 = cube[m - 1]
    f = 2 * d[0] * math.sqrt(phi0 * (1 - phi0))
    sphere[0] = d[0] * (1 - 2 * phi0)
    phi1 = cube[m] * TWO_PI
    sphere[1] = f * math.cos(phi1)
    sphere[2] = f * math.sin(phi1)
    for k in range(1, m):
        phi = cube[m + k] * TWO_PI
        sphere[2 * k + 1] = d[k] * math.cos(phi)
        sphere[2 * k + 2] = d[k] * math.sin(phi)
