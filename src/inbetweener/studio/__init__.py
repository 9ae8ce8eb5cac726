"""The studio: editing a scene by hand.  :mod:`.document` is its core — the document, its revisions,
undo history and file, edited by operations; the server and the page build on it."""
