## care_relres.m - relative CARE residual
##   ||A'X + XA - X G X + Q||_F / (||Q||_F + 2 ||A'X||_F + ||X G X||_F),  G = B R^-1 B'.

function rr = care_relres (A, B, Q, R, X)
  G = B * (R \ B');
  rr = norm (A' * X + X * A - X * G * X + Q, "fro") / ...
       (norm (Q, "fro") + 2 * norm (A' * X, "fro") + norm (X * G * X, "fro"));
endfunction
