"""Analysis: plots and reports of plans and flights."""
