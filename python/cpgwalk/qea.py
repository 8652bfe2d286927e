"""Han & Kim's Quantum-inspired Evolutionary Algorithm (QEA), the optimizer of Park et al.

The optimizer and its result are defined in Rust (``crates/py_cpg/src/qea.rs``, ``records.rs``): see
:class:`QEA` for the encoding, the defaults and the fitness policy. Results use scipy's names
(``x``, ``fun``, ``nit``, ``nfev``) and a ``stop_reason``, as :func:`cpgwalk.optimize` does.

Example:
    >>> import numpy as np
    >>> from cpgwalk import qea_minimize
    >>> r = qea_minimize(lambda x: float(np.sum(x**2)), [(-5, 5)] * 2, generations=200)
    >>> bool(r.fun < 0.1)
    True
"""

from ._core import QEA, History, QeaResult, qea_minimize

__all__ = ["QEA", "History", "QeaResult", "qea_minimize"]
