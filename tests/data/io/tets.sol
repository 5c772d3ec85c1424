MeshVersionFormatted 2
Dimension 3
SolAtVertices
5
1 1
0
0.001
-0.002
0.003
0.1
End
