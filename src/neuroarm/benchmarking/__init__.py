"""Measuring neuroarm itself: a real run timed part by part (:mod:`.run_parts`) and the
stopwatch it uses (:mod:`.stopwatch`). ``benchmarks/`` holds the entry scripts."""
