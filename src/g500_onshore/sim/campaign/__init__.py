"""Campaigns (SPEC section 10): a grid of headless missions flown on a local process pool or
a Dask cluster, with one results table, a report and resumption where it stopped.

* :mod:`.grid`: the campaign file, the grid of dotted scenario keys and its expansion;
* :mod:`.runs`: one run (a headless mission) in a worker;
* :mod:`.executors`: the local pool and the Dask cluster behind one interface;
* :mod:`.results`, :mod:`.report`: ``results.csv``, ``report.html``;
* :mod:`.fingerprint`: what a campaign's results depend on (a folder resumes only its own campaign);
* :mod:`.runner`: the campaign itself (resume, Ctrl-C, ``campaign.json``, ``--force``).
"""
from .executors import DaskCluster, Executor, LocalPool, default_workers
from .grid import CampaignSpec, Run, apply_dotted, expand, load_campaign, parse_campaign
from .runner import CampaignMismatch, CampaignOutcome, check_out, mismatch, run_campaign, summary

__all__ = ["CampaignSpec", "Run", "apply_dotted", "expand", "load_campaign", "parse_campaign",
           "Executor", "LocalPool", "DaskCluster", "default_workers",
           "CampaignOutcome", "CampaignMismatch", "check_out", "mismatch", "run_campaign", "summary"]
