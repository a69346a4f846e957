"""Verification of the spf engine, in three parts the folders show:

- ``scenes/``: one module per verification scene, each with the same contract
  (``harness/contract.py``): Params, initial_conditions, physics, reference, metrics;
- ``common/`` and ``drag/``: what scenes share: checks, profiles, figures, the glass and clump
  caches; the clump-drag suite's set-up, measurements, statistics and report text;
- ``harness/``: the machinery that runs scenes and judges them: runner, verify, report, CLI.
"""
