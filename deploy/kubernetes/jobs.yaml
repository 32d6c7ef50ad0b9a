# The job files, mounted read-only at /jobs in the coordinator (coordinator.yaml). This one
# holds examples/quickstart/rastrigin_ring.textproto as it is (tests/deploy/check_deploy_files.py checks
# that and runs it). Put your own in its place, then recreate the coordinator Job:
#   kubectl create configmap evo-jobs --from-file=path/to/myjob.textproto \
#     --dry-run=client -o yaml | kubectl apply -f -
# and set the Job's args to /jobs/myjob.textproto. A run folder belongs to a job name: a job
# file changed under the same name does not resume the old run (the Job fails with exit 2);
# give the changed job a new name, or remove its run folder to start it afresh.
apiVersion: v1
kind: ConfigMap
metadata:
  name: evo-jobs
  labels: {app.kubernetes.io/name: evo}
data:
  rastrigin_ring.textproto: |
    # Rastrigin in 10 dimensions on 4 steady-state demes in a ring, migrating asynchronously.
    # The everyday test job: fast to evaluate, with many local optima, so migration matters.
    # Run with: evo run examples/quickstart/rastrigin_ring.textproto
    name: "rastrigin-ring"

    problem {
      name: "bench.rastrigin"
      # 10 genes in [-5.12, 5.12]; the maximum fitness is 0 at the origin.
      bench_rastrigin { dimension: 10 }
    }

    demes {
      # 4 islands of 50: 200 individuals in all, as in typical island-model studies.
      count: 4
      size: 50
      engine {
        # The thesis's steady-state 4-tournament (Papers I-III): pick 4, the better 2 breed,
        # their 2 children replace the worse 2. Two tournaments per deme in flight keep
        # workers busy without letting a deme run far ahead of its own results.
        steady_state {
          variant: FOUR_TOURNAMENT
          in_flight: 2
          crossover_probability: 0.9
          mutation_probability: 1.0
        }
      }
      variation {
        # Uniform crossover mixes coordinates; Gaussian steps of 5% of the range per gene
        # (rate 1/n by default) make small moves between Rastrigin's basins.
        vector { crossover: UNIFORM mutation: GAUSSIAN gaussian_sigma: 0.05 }
      }
    }

    migration {
      # Deme i sends to i+1 (SPEC §0, after Fernandez et al. 2002).
      topology: RING
      # Every 500 evaluations of a deme (10 generation equivalents of 50), 5 of its best
      # (10% of a deme) replace the worst 5 of the next deme, as soon as the deme gets there.
      interval: 500
      count: 5
      selection: SELECT_BEST
      replacement: REPLACE_WORST
      synchronous: false
    }

    budget {
      # 40 000 evaluations: 200 generation equivalents of the whole population.
      evaluations: 40000
    }

    # Same seed, same build, one worker: the same run, bit for bit.
    seed: 1

    checkpoint {
      # A crash loses at most 5 s of work.
      every_seconds: 5
    }
