"""People at the controls: ``python -m agents.human`` (see :mod:`agents.human.cli`).

Input (:mod:`.controls`, :mod:`.script`), the loop (:mod:`.loop`), drawing
(:mod:`.hud`, :mod:`.window`: the only pygame module) and files (:mod:`.recording`,
:mod:`.replay`) apart: events in, actions out.
"""
