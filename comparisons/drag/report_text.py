"""The drag suite's report text: tables and discussions generated from the runs and rows."""


def fixed_discussion(summaries, rows):
    return ""


def decelerating_discussion(summaries, rows):
    return ""


def tables_side_by_side(summaries, params_class):
    return ""
