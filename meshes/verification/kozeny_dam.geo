// Homogeneous dam on an impervious base with a horizontal toe drain (Kozeny 1931;
// verification_cases.md): reservoir level H = 10 m at d = 40 m from the upstream end of the
// drain (the focus, x = 0), k = 1e-6 m/s. Kozeny's solution q = k y0, y0 = sqrt(d^2 + H^2) - d,
// phreatic line x = (y^2 - y0^2) / (2 y0), is exact when the upstream face is the equipotential
// h = H through (d, H): the confocal parabola x = u^2/2 - y^2/(2 u^2), u^2 = H^2 / y0, written
// here as a spline through 21 of its points (it runs from x = 40.6155 at y = 0 to x = 40 at
// y = H). Above the reservoir the face continues dry to the crest at y = 11 m. The drain is
// the base for x < 0 (head 0). Quadrilaterals of about 0.5 m; refine with fem.refinements.
// Groups: dam; drain (y = 0, x < 0), base (y = 0, x > 0), upstream (the wetted face),
// upstream_dry, crest (y = 11), left (x = -5).
H = 10; lc = 0.5;
Point(1) = {-5, 0, 0, lc};
Point(2) = {0, 0, 0, lc};
Point(3) = {40.6155281281, 0, 0, lc};
Point(4) = {40.6139893078, 0.5, 0, lc};
Point(5) = {40.6093728468, 1, 0, lc};
Point(6) = {40.6016787452, 1.5, 0, lc};
Point(7) = {40.590907003, 2, 0, lc};
Point(8) = {40.5770576201, 2.5, 0, lc};
Point(9) = {40.5601305966, 3, 0, lc};
Point(10) = {40.5401259324, 3.5, 0, lc};
Point(11) = {40.5170436276, 4, 0, lc};
Point(12) = {40.4908836822, 4.5, 0, lc};
Point(13) = {40.4616460961, 5, 0, lc};
Point(14) = {40.4293308693, 5.5, 0, lc};
Point(15) = {40.393938002, 6, 0, lc};
Point(16) = {40.355467494, 6.5, 0, lc};
Point(17) = {40.3139193453, 7, 0, lc};
Point(18) = {40.269293556, 7.5, 0, lc};
Point(19) = {40.2215901261, 8, 0, lc};
Point(20) = {40.1708090555, 8.5, 0, lc};
Point(21) = {40.1169503443, 9, 0, lc};
Point(22) = {40.0600139925, 9.5, 0, lc};
Point(23) = {40, 10, 0, lc};
Point(24) = {39.8707390931, 11, 0, lc};
Point(25) = {-5, 11, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Spline(3) = {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23};
Line(4) = {23, 24};
Line(5) = {24, 25};
Line(6) = {25, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6};
Plane Surface(1) = {1};
Recombine Surface {1};
Physical Surface("dam") = {1};
Physical Curve("drain") = {1};
Physical Curve("base") = {2};
Physical Curve("upstream") = {3};
Physical Curve("upstream_dry") = {4};
Physical Curve("crest") = {5};
Physical Curve("left") = {6};
