"""Forward (and, where the seed gives one, inverse) MR damper models; see the package docstring."""

from baja_control.damper.models.bingham import BinghamModel, ModifiedBinghamModel
from baja_control.damper.models.bls import BLSModel, bls_regressor
from baja_control.damper.models.bouc_wen import BoucWenModel
from baja_control.damper.models.kwok import KwokModel
from baja_control.damper.models.polynomial import PolynomialModel
from baja_control.damper.models.tanh import TanhModel

#: Any of the damper models (a fitted or preset model).
DamperModel = BinghamModel | ModifiedBinghamModel | BoucWenModel | KwokModel | TanhModel | PolynomialModel | BLSModel

__all__ = [
    "BLSModel",
    "BinghamModel",
    "BoucWenModel",
    "DamperModel",
    "KwokModel",
    "ModifiedBinghamModel",
    "PolynomialModel",
    "TanhModel",
    "bls_regressor",
]
