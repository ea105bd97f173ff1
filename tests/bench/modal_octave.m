% Octave side of tests/bench/run: the benchmark bicycle's eigenvalues at N speeds over
% 0..10 m/s, building A(u) = [0 I; -M\K(u) -M\C(u)] and calling eig (values only, and with
% right and left eigenvectors), timed inside Octave. Prints median microseconds per speed.
function modal_octave(n, reps)
  M  = [80.81722, 2.31941332208709; 2.31941332208709, 0.29784188199686];
  C1 = [0.0, 33.86641391492494; -0.85035641456978, 1.68540397397560];
  K0 = [-794.1195, -25.501260323012443; -25.501260323012443, -7.8803228177904258];
  K2 = [0.0, 76.59734589573222; 0.0, 2.65431523794604];
  u = linspace(0, 10, n);
  tv = zeros(reps, 1); tf = zeros(reps, 1); chk = 0;
  for r = 1:reps
    t0 = tic;
    for i = 1:n
      A = [zeros(2), eye(2); -M \ (K0 + u(i)^2 * K2), -M \ (u(i) * C1)];
      e = eig(A);
      chk = chk + real(e(1));
    end
    tv(r) = toc(t0) / n * 1e6;
    t0 = tic;
    for i = 1:n
      A = [zeros(2), eye(2); -M \ (K0 + u(i)^2 * K2), -M \ (u(i) * C1)];
      [V, D, W] = eig(A);
      chk = chk + real(D(1));
    end
    tf(r) = toc(t0) / n * 1e6;
  end
  printf("octave eig (values only): median %.3f us/speed\n", median(tv));
  printf("octave eig (right+left vectors): median %.3f us/speed [checksum %.6g]\n", median(tf), chk);
end
