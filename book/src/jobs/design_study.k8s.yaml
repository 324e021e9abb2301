# A design study as a Kubernetes indexed job: one pod per shard, each writing its shard file to a
# shared volume. Once the job completes:
#   kubectl run hexopt-merge --rm -i --restart=Never --image=hexopt:latest \
#     --overrides='{"spec":{"volumes":[{"name":"results","persistentVolumeClaim":{"claimName":"hexopt-results"}}],
#       "containers":[{"name":"merge","image":"hexopt:latest","command":["hexopt","study","merge","/results/power_study"],
#       "volumeMounts":[{"name":"results","mountPath":"/results"}]}]}}'
apiVersion: batch/v1
kind: Job
metadata:
  name: hexopt-power-study
spec:
  completions: 4
  parallelism: 4
  completionMode: Indexed
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: hexopt:latest        # an image with the hexopt binary and the repository's scenarios/
          workingDir: /hexopt
          command: ["sh", "-c"]
          args:
            - >-
              hexopt study design scenarios/loading_set1.toml
              --param machine.actuator.power.engine_power --values 60e3,90e3,125e3,160e3
              --out /results/power_study
              --shard $((JOB_COMPLETION_INDEX + 1))/4
          resources:
            requests: { cpu: "1", memory: 256Mi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: hexopt-results }
