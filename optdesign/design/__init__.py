"""The design search and what judges it: named constraints (Eqs. 6-12), the
objectives' behaviour, the one NLP, the multi-start search, the tolerance LP,
sensitivities, Monte Carlo yield and the robust search. Importing the package
imports none of them."""
