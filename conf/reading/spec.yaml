# @package _global_
# The spec's reading of the paper (docs/explanation/the-paper.md): every choice at the value the spec
# fixed. It changes nothing, so runs under it keep the digests they always had.
