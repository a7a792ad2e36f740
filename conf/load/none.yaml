defaults:
  - base_none
  - _self_
name: none
