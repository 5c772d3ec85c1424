MeshVersionFormatted 2

Dimension 2

SolAtVertices
5
1 1
0.01
0.02
0.03
0.04
0.05

End
