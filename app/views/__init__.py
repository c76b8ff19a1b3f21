"""Editor views: each draws part of the Document and edits it only through the Document."""
