# DeWolf et al. 2016 dynamics adaptation (the-paper.md#network); n_neurons is the top-level key.
defaults:
  - base_adaptation
  - _self_
name: network           # network (the paper's SNN) | integral (adaptation=integral) | none (adaptation=none)
integral: null          # the integral term's gains (adaptation=integral only)
backend: fused          # fused (compiled kernel, tested equal) | nengo (reference simulator)
precision: 64           # bits of the network's floats: 64 | 32 (nengo's precision setting; both
                        # backends; 32 is tested against nengo at 32 bits, README "Speed")
input_map: sct          # the map of the scaled joint state onto the sphere: sct (the reference
                        # library's, nengo's spherical_transform_sct) | tfww (the records made
                        # before it was corrected; adaptation/scaling.py)
threads: null           # numba threads of the fused kernel; null = all cores or 1, whichever steps faster
                        # (measured as it runs, adaptation/threads.py; 1 per job in parallel sweeps)
n_ensembles: 5          # choice (reference example); 1 is the "one SNN of 5000" reading
radius: null            # null -> sqrt(n_input + 1) = sqrt(11) for the Jaco2
intercepts:             # u ~ triangular; intercept = CosineSimilarity(d + 2).ppf(1 - u)
  left: 0.35
  mode: 0.45
  right: 0.55
tau_input: 0.012        # s
tau_output: 0.2         # s
tau_training: 0.012     # s
pes_pre_synapse: 0.005  # s
pes_reference_neurons: null  # null: nengo's PES, its step divided by n_neurons (the paper's
                        # nengo). A number n_ref: the step is divided by n_ref instead, as a
                        # rule not divided by n would take; a hypothesis test of the ensemble-
                        # size claim (src/neuroarm/studies/pes_scaling/), never the paper's method
tau_rc: 0.02            # s, LIF membrane
tau_ref: 0.002          # s, LIF refractory period
