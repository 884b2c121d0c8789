"""Explanation assembly: from a search result to what the user is told."""
