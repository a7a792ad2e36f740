"""What every study shares: runs per condition, statistics, verdict rules, tables, the
staging of a build, generated blocks and the run catalogue."""
