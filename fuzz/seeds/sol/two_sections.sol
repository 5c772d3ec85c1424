MeshVersionFormatted 2
Dimension 2
SolAtVertices
3
1 1
1
-2
3.5e-7
SolAtTriangles
1
1 1
9
End
