## care_refined.m - the reference CARE solution of care_reference.m and paper_gains_reference.m:
## Octave's care() (control package, SLICOT SB02OD) on the problem rescaled by
## T = diag(Q_ii^(-1/4)) when `scaled` (states with a zero weight stay unscaled), transformed
## back, then Newton (Kleinman) steps with lyap() while the relative residual (care_relres.m)
## decreases. Returns P (X), K = R \ (B' P), the residual before (rr0) and after (rr) the
## refinement and the number of Newton steps.

function [X, K, rr0, rr, steps] = care_refined (A, B, Q, R, scaled)
  n = rows (A);
  if (scaled)
    t = diag (Q) .^ (-1/4);
    t(! isfinite (t)) = 1;   # a zero weight: leave that state unscaled
  else
    t = ones (n, 1);
  endif
  T = diag (t);
  Xs = care (T \ A * T, T \ B, T * Q * T, R);
  X = T \ Xs / T;
  X = (X + X') / 2;
  rr0 = care_relres (A, B, Q, R, X);
  rr = rr0;
  G = B * (R \ B');
  steps = 0;
  for k = 1:5
    Res = A' * X + X * A - X * G * X + Q;
    dX = lyap ((A - G * X)', (Res + Res') / 2);   # (A - G X)' dX + dX (A - G X) + Res = 0
    X1 = X + (dX + dX') / 2;
    r1 = care_relres (A, B, Q, R, X1);
    if (! (r1 < rr))
      break;
    endif
    X = X1;
    rr = r1;
    steps = k;
  endfor
  K = R \ (B' * X);
endfunction
