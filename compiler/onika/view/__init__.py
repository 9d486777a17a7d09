"""`onika view`: the workbench, the paper's interface as a local web page.

    server.py   the Starlette application: HTTP for the documents, one
                WebSocket for everything live, the safety checks
    project.py  the documents: listing, pictures (draw.py), diagnostics,
                lexicon, a file's text; made afresh for every request
    live.py     the attachment to a running program (onika.client)
    runlog.py   a finished run (plot.load_run) and its rendered frames
    static/     the page: plain HTML, CSS and JavaScript, no web assets
"""
