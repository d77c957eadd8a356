# A railwear forecast as a Kubernetes Indexed Job of 8 shards.
#   kubectl apply -f cluster/indexed-job.yaml
# Each pod runs shard JOB_COMPLETION_INDEX + 1 of RAILWEAR_SHARDS and writes
# its partitions to the shared volume; once the Job is complete, run
#   railwear merge /data/shards --fleet /data/fleet.toml --output-dir /data/out
# (a second Job, or by hand). The image holds the railwear binary and shard.sh.
apiVersion: batch/v1
kind: Job
metadata:
  name: railwear-forecast
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: railwear:latest
          command: ["/bin/sh", "/opt/railwear/shard.sh", "--fleet", "/data/fleet.toml"]
          env:
            - name: RAILWEAR_SHARDS
              value: "8"
            - name: RAILWEAR_OUT
              value: /data/shards
          resources:
            requests:
              cpu: "16"
              memory: 16Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: railwear-data
