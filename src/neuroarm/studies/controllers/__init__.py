"""The controller comparison: PD only, PD + integral term, PD + spiking network, with
the energy estimate per step."""
