"""Set 4 of Tittley, Pearce & Couchman 2001 (sec. 4, Figure 1): a clump falling through a
mixed gas and dark-matter cluster halo. The halo model, the clumps, the paths and the checks of
the paper's findings across the seven runs."""
