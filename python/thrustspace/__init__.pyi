from ._thrustspace import *  # noqa: F401,F403
from ._thrustspace import __version__ as __version__
import numpy
import numpy.typing as npt

def status_names(status_code: npt.ArrayLike) -> numpy.ndarray: ...

AUDIT_RECORD_DTYPE: numpy.dtype
