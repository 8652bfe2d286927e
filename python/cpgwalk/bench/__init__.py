"""Timing runs (``cpgwalk bench WHAT``), one module per benchmark; each measures and formats, the CLI prints.

:mod:`.cpg` (the Rust oscillator against NumPy), :mod:`.sim` (episode throughput per physics profile), :mod:`.qea`
(optimizer overhead), :mod:`.engines` (rapier against MuJoCo), :mod:`.parallel` (process pool and Ray),
:mod:`.envs` (the Gymnasium environments), :mod:`.viz` (Rerun logging against simulation).
"""
