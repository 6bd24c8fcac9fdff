"""Semi-active control laws per corner (seed Ch. 2.4.1, eq. 1-8 and eq. 60): the one
definition, a numba kernel that the system controller, the quarter-car hook and the batched
sweep kernel all call.

Sign convention (stated once, used by every law here):

- ``zs`` body (sprung mass) absolute vertical velocity at the corner, up positive [m/s];
- ``zu`` wheel (unsprung mass) absolute vertical velocity, up positive [m/s];
- ``zsu = zs - zu`` vertical relative velocity, positive when the masses SEPARATE
  (suspension extends) [m/s];
- ``xmr`` the damper's own stroke velocity, positive in extension [m/s] (eq. 60);
- the returned demand ``F_SA`` [N] is positive in TENSION (it pulls the masses
  together, resisting extension), the sign of F_SA in eq. 1-8 and of the axial
  damper force in baja_sim.state. A dissipative damper can only deliver
  ``F_SA * rel >= 0``; every law here respects that by construction.

``rel`` is the relative velocity the conditions use: ``zsu`` (eq. 7) or ``xmr`` (eq. 60).
Conditions use strict inequalities as in the seed: a product exactly zero gives zero force.
The law is chosen by its code (:data:`baja_control.names.LAW_CODES`); gains are validated
by :class:`baja_control.control.params.LawParams` (finite, >= 0; bias in [0, 1]).
"""

from __future__ import annotations

from numba import njit

from baja_control.names import LAW_CODES, Law

# The codes of baja_control.names.LAW_CODES as module constants: numba folds them into the branches.
PASSIVE = LAW_CODES[Law.PASSIVE]
SKYHOOK = LAW_CODES[Law.SKYHOOK]
GROUNDHOOK = LAW_CODES[Law.GROUNDHOOK]
HYBRID = LAW_CODES[Law.HYBRID]
SKYHOOK_2STATE = LAW_CODES[Law.SKYHOOK_2STATE]


@njit(cache=True)
def law_demand(
    code: int, zs: float, zu: float, rel: float, gain_nspm: float, bias: float, c_on_nspm: float, c_off_nspm: float
) -> float:
    """Semi-active demand F_SA [N] (tension +) of law ``code`` at one corner.

    - passive (0): 0, the MR damper off;
    - skyhook (1, eq. 1 and 3): ``G zs`` where ``zs rel > 0``, else 0;
    - groundhook (2, eq. 4 and 6): ``-G zu`` where ``zu rel < 0``, else 0;
    - hybrid (3, eq. 7-8): ``G (a sigma_sky + (1 - a) sigma_gnd)``, ``a = bias`` (1 skyhook,
      0 groundhook); with ``rel = xmr`` the seed's handling variant (eq. 60);
    - 2-state skyhook (4, Ch. 2.4.1.3): damping ``c_on`` where ``zs rel > 0`` else ``c_off``,
      times ``rel``; 2-state groundhook (5): ``c_on`` where ``zu rel < 0`` else ``c_off``.
    """
    sky_on = zs * rel > 0.0
    gnd_on = zu * rel < 0.0
    if code == PASSIVE:
        return 0.0
    if code == SKYHOOK:
        return gain_nspm * (zs if sky_on else 0.0)
    if code == GROUNDHOOK:
        return gain_nspm * (-zu if gnd_on else 0.0)
    if code == HYBRID:
        return gain_nspm * (bias * (zs if sky_on else 0.0) + (1.0 - bias) * (-zu if gnd_on else 0.0))
    if code == SKYHOOK_2STATE:
        return (c_on_nspm if sky_on else c_off_nspm) * rel
    return (c_on_nspm if gnd_on else c_off_nspm) * rel  # groundhook_2state
