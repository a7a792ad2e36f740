"""The paper's own study: every published number beside ours (comparison.md, Table 1),
Figs 1-5, the steps against the targets' geometry, and the README's claims blocks."""
