"""Abstraction: the abstractable predicates ℙ, the lattice of user models, and abstract PDDL."""
