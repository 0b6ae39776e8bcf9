"""Physics terms, one module per family; `forces.interact` sums the enabled ones in one pass."""
