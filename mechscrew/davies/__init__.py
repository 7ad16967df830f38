"""The Davies method on plain arrays (numpy and networkx only): graph, networks, ranks, idle freedoms, self-stresses."""
