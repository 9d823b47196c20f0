"""Printed data of the thesis's Ch. 4 trials, shared by tests/test_mu_crit.py and
examples/mu_crit_report.py (known answers: typed from the thesis, never from our output).

Table 4.1 ("House", right palm): side -> (printed mu_crit, outcome at mu = 0.2, at mu = 0.9).
Table 4.2 ("Pseudotriangle"): side -> (left-palm row, right-palm row), each row as above.
"""

TABLE_4_1 = {"a": (0.79, "slide", "roll"), "b": (1.27, "slide", "slide"),
             "c": (0.15, "roll", "roll"), "d": (1.0, "slide", "slide"),
             "e": (0.73, "slide", "roll")}
TABLE_4_2 = {"a": ((0.55, "slide", "roll"), (0.88, "slide", "roll")),
             "b": ((2.7, "slide", "slide"), (1.8, "slide", "slide")),
             "d": ((1.75, "slide", "slide"), (2.17, "slide", "slide"))}
