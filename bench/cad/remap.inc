// Included by the parts after their placement (Rotate / Translate), which renumbers every face of the moved
// volume. Before the placement a part stores old() = Abs(Boundary{Volume{...};}), after it new() = the same
// list again (the same faces in the same order, with their new tags); then
//   grp() = some_faces();
//   Call Remap;                  (on a line of its own: a macro returns to the next line)
// turns grp() from tags before the placement into tags after it.
Macro Remap
  remap_tmp() = {};
  For remap_i In {0:#grp()-1}
    For remap_j In {0:#old()-1}
      If (old(remap_j) == grp(remap_i))
        remap_tmp() += new(remap_j);
      EndIf
    EndFor
  EndFor
  grp() = Unique(remap_tmp());
Return
