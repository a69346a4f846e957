"""Report companions: per scene, the report hooks kept out of the scene's module and so out of
its code hash (harness/contract.report_hook). A module here is named after its scene
(``drag_decelerating.py`` for scene ``drag_decelerating``) and holds report code only: a hook
added here re-judges and redraws the stored runs, where one added to the scene's own file would
invalidate them.
"""
