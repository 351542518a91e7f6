"""sim layer: the headless closed loop (``loop.py``) and campaigns of runs (``campaign/``).

Beside ``gnc/`` (what flies on shore) and ``trials/`` (bag I/O, analysis, identification):
the simulation flies ``gnc/cycle.py`` against the plant and the vehicle side of ``vehicle/``.
"""
