"""The paper's "faster in test" split into the learning transient, the geometry and the rest."""
