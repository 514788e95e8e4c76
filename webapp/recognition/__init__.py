"""Plan recognition (thesis chapter 5): trajectories, smoothing, features, the parameterized Markov chain."""
