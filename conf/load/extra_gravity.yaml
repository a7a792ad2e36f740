# u += factor * g(q): the reference example's "extra gravity" (spec §5, paper choice).
name: extra_gravity
factor: 4.0
