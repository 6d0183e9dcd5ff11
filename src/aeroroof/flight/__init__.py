"""A flight of the nailing executive, simulated or real, and its run record.

:mod:`~aeroroof.flight.execute` builds the executive and runs it to the end (both backends use
it); :mod:`~aeroroof.flight.simulated` flies it against the MuJoCo world (the only module here
that imports the simulator); :mod:`~aeroroof.flight.record` is the one run record of simulated
and real flights with its summary and run directory; :mod:`~aeroroof.flight.events` the
events.jsonl rows it adds; :mod:`~aeroroof.flight.faults` the faults a simulated flight can
inject; :mod:`~aeroroof.flight.summary_table` the terminal table of a run.

Nothing is re-exported here, so importing a lean module (the record, for ``aeroroof fly``)
never pulls in MuJoCo.
"""
