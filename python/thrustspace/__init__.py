"""Thrustspace: exact attainable sets, failure audits, reliability, control allocation and
closed-loop simulation of spacecraft thruster layouts.

The bindings of the C++ libraries (python/README.md)::

    import thrustspace as ts
    layout = ts.load_layout("layouts/ghobadi2020-config3.json")
    ams = ts.attainable_set(layout, sphere=0.1)
    print(ams.volume, ams.inscribed_radius, ams.sphere_covered)

Thrusters are named by id (str), by 0-based index (int) or by an id list "1,8". Bad input raises
thrustspace.InputError (a ValueError) whose message names the source, the field and what was
expected, as the command-line tool's does.
"""

from . import _thrustspace
from ._thrustspace import (  # noqa: F401
    ALLOCATORS,
    LAYOUT_FORMATS,
    STATUS_NAMES,
    Allocation,
    Allocator,
    AttainableSet,
    AuditResult,
    AuditStream,
    InputError,
    Layout,
    Redundancy,
    __version__,
    attainable_set,
    audit,
    audit_records,
    compare,
    export_layout,
    import_layout,
    load_layout,
    make_allocator,
    mask_ids,
    redundancy,
    reliability,
    render_ams,
    simulate,
)


def __getattr__(name):
    # numpy is imported when an array is first needed, so that the module loads without it.
    if name == "AUDIT_RECORD_DTYPE":
        return _thrustspace._audit_record_dtype()
    raise AttributeError(f"module 'thrustspace' has no attribute {name!r}")


def status_names(status_code):
    """The status names ("exact", "saturated", "infeasible") of a batch's status_code array."""
    import numpy

    return numpy.asarray(STATUS_NAMES)[numpy.asarray(status_code, dtype=numpy.intp)]


__all__ = [
    "ALLOCATORS",
    "LAYOUT_FORMATS",
    "AUDIT_RECORD_DTYPE",
    "STATUS_NAMES",
    "Allocation",
    "Allocator",
    "AttainableSet",
    "AuditResult",
    "AuditStream",
    "InputError",
    "Layout",
    "Redundancy",
    "__version__",
    "attainable_set",
    "audit",
    "audit_records",
    "compare",
    "export_layout",
    "import_layout",
    "load_layout",
    "make_allocator",
    "mask_ids",
    "redundancy",
    "reliability",
    "render_ams",
    "simulate",
    "status_names",
]
