"""Data files shipped with ei_framework (the word list of the Alphabet Soup world)."""
