"""The clump-drag suite of Tittley, Pearce & Couchman 2001: set-up, measurements, figures and the
checks across its cases."""
