# comment
Dimension 3 SolAtVertices 2 1 1 0 1 End
