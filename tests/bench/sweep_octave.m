% Octave side of tests/bench/run: eig over the default vehicle's A(u) = Am/u + A0 + u A1 at N
% speeds 1..20 m/s (the matrices written by bench_sweep), eigenvalues with right eigenvectors
% as trike's sweep computes them, timed inside Octave.
function sweep_octave(dir, N, reps)
  fid = fopen([dir "/sweep_A.txt"]); n = fscanf(fid, "%d", 1);
  M = fscanf(fid, "%f", 3 * n * n); fclose(fid);
  Am = reshape(M(1:n*n), n, n)'; A0 = reshape(M(n*n+1:2*n*n), n, n)'; A1 = reshape(M(2*n*n+1:end), n, n)';
  u = linspace(1, 20, N); t = zeros(reps, 1); chk = 0;
  for r = 1:reps
    t0 = tic;
    for k = 1:N
      [V, D] = eig(Am / u(k) + A0 + u(k) * A1);
      chk = chk + real(D(1));
    end
    t(r) = toc(t0) / N * 1e6;
  end
  printf("octave eig loop (values and vectors): median %.3f us/speed [checksum %.6g]\n", median(t), chk);
end
