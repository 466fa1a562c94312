# Sweeps (process spawning, resumable runs), tables and plots: `evtrack sweep`.
evtrack_module(NAME study DEPS evtrack::solvers evtrack::io)
