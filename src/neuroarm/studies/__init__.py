"""The studies: each folder one study of the run records (its measure, its report, its
figures' data, and the rules it applies, committed before its runs), over ``common/`` (runs per
condition, statistics, verdict rules, tables, blocks); :mod:`neuroarm.studies.registry` is
what ``make figures`` loops over."""
