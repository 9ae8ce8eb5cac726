"""Outputs: frames drawn by a pool of workers and written as PNG, PNG sequences, GIF, MP4 or WebM
(:mod:`.render`), the encoders (:mod:`.encode`) and the contact sheet (:mod:`.sheet`)."""
