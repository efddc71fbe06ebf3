"""What the lessons show beyond one agent: many runs at once, exact answers, the book's experiments,
figures and the explorer. Imports the core only; import each module by name
(`from qlearn_helpers.course.oracle import value_iteration`)."""
