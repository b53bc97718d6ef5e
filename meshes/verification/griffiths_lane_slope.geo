// Griffiths & Lane (1999), Example 1: a homogeneous 2:1 slope, H = 10 m high, with no
// foundation layer (depth factor D = 1): the rough rigid base lies at the toe. Crest 1.2 H =
// 12 m long behind the slope, base 3.2 H = 32 m, as in their Fig. 2. Quadrilaterals of about
// lc = 1 m (refine with fem.refinements). Groups: soil; base (y = 0, fixed), left (x = 0,
// roller), crest (y = H), face (the slope).
H = 10; crest = 12; lc = 1.0;
Point(1) = {0, 0, 0, lc};
Point(2) = {crest + 2 * H, 0, 0, lc};
Point(3) = {crest, H, 0, lc};
Point(4) = {0, H, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Recombine Surface {1};
Physical Surface("soil") = {1};
Physical Curve("base") = {1};
Physical Curve("face") = {2};
Physical Curve("crest") = {3};
Physical Curve("left") = {4};
