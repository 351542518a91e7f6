"""Trial-bag analysis: the article's Table 4 indicators and more (Section 4, Eq. 16).

:func:`analyse_trial` turns a :class:`~g500_onshore.trials.bagio.TrialData` into a flat dict
of indicators plus a ``"series"`` entry (NumPy arrays for the figures of ``report.py``);
:func:`metrics` strips the series (JSON-ready). ``g500 analyse`` is :mod:`g500_onshore.cli.analyse`.

The modules: :mod:`.trial` (:func:`analyse_trial`, the indicators of one bag), :mod:`.legs`
(the active leg, phase and driver of each navigation sample, from the progress records or
replayed), :mod:`.events` (waypoint arrivals, interruptions of autonomy, navigation gaps) and
:mod:`.coverage` (coverage completeness).

Rules (documented here once; the report repeats them):

* **Active leg of each navigation sample.** With a ``mission_progress`` stream (the bridge's
  and the simulator's bags), a sample takes the leg (``start`` -> ``target``), ``phase`` and
  ``source`` (who drove) of the latest progress record at or before its bag time (both are stamped by the
  same recorder clock, immune to a vehicle/shore clock offset); a record older than 1 s leaves
  the sample without a leg. Without progress (a plain ``rosbag record`` on the vehicle:
  navigation, setpoints, maybe joy) the legs are replayed offline with the bridge's own
  cascade switching, :class:`~g500_onshore.gnc.guidance.PathGuidance` (Eq. 13-17), on the
  waypoints of ``--mission`` (else the bag's ``path`` topic with the mission defaults of
  ``config/mission_harbour.yaml`` for the radii and tolerances), fed with every valid sample
  from the mission start on. Who drove then comes from the setpoints: the latest setpoint
  message within 1 s with ``frame_id`` "open_loop"/"radio_open_loop" means joystick, any other
  frame autonomy, none within 1 s idle; no setpoint topic at all means autonomy throughout.
  The mission starts at the first autonomy sample.
* **Samples counted in Table 4.** Cross-track error e (Eq. 16) relative to the active leg,
  over the navigation samples under autonomy (source "autonomy") until the mission is done:
  the ``tracking`` and ``turning`` phases (while turning at waypoint k+1 the leg is still
  k -> k+1, as in the bridge and the headless simulator, so ``g500 analyse`` of a simulator
  bag agrees with ``g500 simulate``); ``include_turning=False`` counts tracking only, and
  ``tracking_rmse`` ... always give the tracking-only figures. Joystick override, safety,
  idle, paused, done and aborted are excluded. Non-finite samples and invalid navigation (latitude = longitude = 0, COLA2's mark)
  are excluded; if *every* sample has latitude = longitude = 0 the source simply does not
  fill the global position (e.g. a simulator) and the rule is not applied (a warning says so).
* **Which position.** ``rmse, mae, sd, max_abs, samples`` are the headline figures: on the
  simulator's true position when the bag has ground truth (SPEC section 7: what the sensor
  actually covered), else on the navigation. ``nav_*`` are always the navigation-based ones,
  ``truth_*`` the ground-truth-based ones (when present); ``basis`` names the headline's.
  SD is the population standard deviation (ddof = 0).
* Yaw error = wrap(psi - psi_d) with psi_d from the progress records (or the replay); depth
  error = D - the leg target's depth, RMS over autonomy samples from the first time |error|
  <= ``depth_tolerance`` (``depth_rmse``, ``depth_reached_at``, ``depth_error_mean`` as in
  ``trials/indicators.py``, shared with the simulator); saturation share = setpoint messages under autonomy with any
  |setpoint| >= 0.999; coverage completeness = share of a 0.25 m grid over the coverage
  rectangle within R_AUV of the actual track (mission start to end).

* **What happened** (``interruptions``): from the mission start on, every run of progress
  records whose driver is not autonomy, as an interval ``{kind, start, end, duration,
  reason}``: ``safety stop`` (source "safety"), ``supervisor abort`` (a safety stop whose
  reason is the safety supervisor's abort), ``operator stop`` (the stop button),
  ``joystick override``, ``autonomy off`` (idle: paused or aborted by a service). The reason
  is the bridge's own, from the interval's first record (the reasons seen after it, when they
  differ, are listed in ``reasons``). An interval ends at the first record with another
  driver (or the last record of it). Each one is also a warning. Without progress records,
  joystick overrides come from the setpoints' frame ids.
* **Navigation gaps** (``nav_gaps``): every gap between navigation messages longer than the
  bridge's navigation timeout (``timeouts.navigation`` of ``config/bridge.yaml``, 1 s), in bag
  time and in header stamps alike (a recorder that fell behind bunches bag times only), as
  ``{start, end, duration}`` in bag time; each one is also a warning.
* **Waypoints reached** counts as the operator does (the bridge's "waypoint k+1 of n"): the
  start waypoint once the mission started, then every waypoint arrived at; a completed mission
  reached all of them.

* **Given mission** (``--mission FILE``, ``replay=True``): the legs, phases and the mission's
  timing are replayed from that mission as above even when the bag has progress records, which
  then give only the interruptions; ``leg_source`` and a warning say so.
* **Time window** (``--from T0 --to T1``, :mod:`.window`): only the messages with bag time in
  [start + T0, start + T1] are analysed, start = the first navigation message's bag time.

Times in the output are seconds relative to ``t0`` (the first navigation message's bag time)
unless named ``*_abs``.
"""
from __future__ import annotations

from .trial import analyse_trial, metrics
from .window import analyse_window, window_trial

__all__ = ["analyse_trial", "analyse_window", "metrics", "window_trial"]
