"""Figures of each chapter, drawn with matplotlib from data the studies compute."""
